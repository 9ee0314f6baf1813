# The record search, small: 3 seeded random starts looked at on 8 slices of rho1 in [0.05, 50],
# then a climb (a (1+1) strategy in the five scale-free design parameters and rho1 / d1) from
# the best, 8 designs in all, one batch (a few minutes on 2 cores). The best slice is proved by
# the exact pipeline and drawn. The full search: config/studies/record_full.yaml.
record: {seed: 1, starts: 3, designs: 8, minutes: 20, slices: 8, step: 0.05, batches: 1}
slices: []
sweeps: []
trajectories: []
