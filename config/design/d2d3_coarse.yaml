# The design map of config/design/d2d3.yaml on a coarser grid: 11 x 11 designs (steps of 1.5 in
# d2 and d3), the same range of rho1 and boundaries to 1e-6 relative; about 10 times cheaper.
#   snakemake --cores 2 --configfile config/design/d2d3_coarse.yaml
design_maps:
  - {name: d2d3_coarse, geometry: paper, vary: {d2: [10, 25, 11], d3: [15, 30, 11]},
     rho1: [0.05, 50], batches: 8}
slices: []
sweeps: []
trajectories: []
connect: []
joint_limits: []
