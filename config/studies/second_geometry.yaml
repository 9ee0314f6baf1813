# The paper's Fig. 7: the second manipulator (a flat platform, d2 + d3 = d1) at rho1 = 5 and 20,
# with a sweep of its cusp count.
slices:
  - {geometry: second, rho1: 5}
  - {geometry: second, rho1: 20}
sweeps:
  - {geometry: second, rho1: {from: 0.05, to: 25, step: 0.05}}
modes: {box: [0, 25, 0, 25]}
trajectories: []
# The two slices as one figure, like the paper's Fig. 7.
panels:
  - {geometry: second, rho1: [5, 20]}
