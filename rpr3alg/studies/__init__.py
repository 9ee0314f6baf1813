"""Studies over many geometries: the paper's conjecture on every factor of the resultant, and
the maximum number of cusps."""
