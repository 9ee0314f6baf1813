# The paper's conjecture ("all cusp points were determined by the 24th-order polynomial Q"),
# tested on every factor of the degree-96 resultant: 250 seeded random geometries x 4 random
# slices = 1000 geometry-slice pairs, in 8 batches (about 6 minutes on 2 cores). The verdict is
# printed at the end of the run and kept in results/studies/conjecture/verdict.txt.
conjecture: {seed: 1, geometries: 250, slices: 4, batches: 8, digits: 30}
slices: []
sweeps: []
trajectories: []
