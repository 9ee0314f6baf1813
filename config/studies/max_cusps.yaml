# The largest number of cusps in a slice: the paper's manipulator, the second one and 8 seeded
# random geometries, each visited on every interval of constant cusp count of rho1 in
# [0.05, 50] (between consecutive exact critical values), in 3 batches (about 2 minutes on
# 2 cores). The geometries reaching the maximum are re-analysed by the exact pipeline and drawn.
max_cusps: {seed: 1, geometries: 8, include: [paper, second], from: 0.05, to: 50, batches: 3}
slices: []
sweeps: []
trajectories: []
