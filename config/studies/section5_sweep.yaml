# The paper's Section 5: the cusp count of the paper's manipulator over rho1 in [0.05, 50],
# 1000 certified slices in 4 batches, plus the slices the paper draws.
slices:
  - {geometry: paper, rho1: 0.05}
  - {geometry: paper, rho1: 2}
  - {geometry: paper, rho1: 2.8}
  - {geometry: paper, rho1: 6}
  - {geometry: paper, rho1: 27}
  - {geometry: paper, rho1: 31}
sweeps:
  - {geometry: paper, rho1: {from: 0.05, to: 50, step: 0.05}}
method: kernel
trajectories: []
# The paper's Fig. 5: the slices it draws, as one panel.
panels:
  - {geometry: paper, rho1: [0.05, 2, 2.8, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 27, 29, 31]}
