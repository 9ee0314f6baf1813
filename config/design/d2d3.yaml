# A design map of the paper's manipulator (issue: design maps): d2 and d3 varied over 31 x 31
# designs around the paper's (d2 = 16.54, d3 = 20.84), the others the paper's; every design's
# maximum number of cusps over the slices rho1 in [0.05, 50], from its exact critical values,
# and the boundaries between neighbouring designs that differ, by bisection to 1e-6 relative.
#   snakemake --cores 2 --configfile config/design/d2d3.yaml
design_maps:
  - {name: d2d3, geometry: paper, vary: {d2: [10, 25, 31], d3: [15, 30, 31]}, rho1: [0.05, 50],
     batches: 16}
slices: []
sweeps: []
trajectories: []
connect: []
joint_limits: []
