# The maximum-cusp study at the scale of a design study: 1000 seeded random geometries (the ranges of
# rpr3alg/studies/sampling.py), every count interval of rho1 in [0.05, 50] visited once, in 40
# batches (two at a time on 2 cores). The geometries reaching the maximum are re-analysed by the
# exact pipeline and drawn. About 1.5 hours on 2 cores (see the README's benchmark section).
max_cusps: {seed: 1, geometries: 1000, include: [], from: 0.05, to: 50, batches: 40}
slices: []
sweeps: []
trajectories: []
