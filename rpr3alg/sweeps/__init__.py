"""rho1 symbolic: certified sweeps over rho1 and the exact critical values where the cusp
count changes."""
