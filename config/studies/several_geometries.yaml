# A small design study: the paper's manipulator against three variants of its platform, each at
# two slices and over a sweep of rho1 (kernel route, the fast one; same Q as the paper's route).
geometries:
  wide:  {A2x: 15.91, A3x: 0, A3y: 10, d1: 20, d2: 16.54, d3: 20.84}
  small: {A2x: 15.91, A3x: 0, A3y: 10, d1: 8.52, d2: 8.27, d3: 10.42}
  skew:  {A2x: 15.91, A3x: 5, A3y: 10, d1: 17.04, d2: 16.54, d3: 20.84}
slices:
  - {geometry: paper, rho1: 17}
  - {geometry: wide, rho1: 17}
  - {geometry: small, rho1: 17}
  - {geometry: skew, rho1: 17}
sweeps:
  - {geometry: paper, rho1: {from: 0.1, to: 40, step: 0.1}}
  - {geometry: wide, rho1: {from: 0.1, to: 40, step: 0.1}}
  - {geometry: small, rho1: {from: 0.1, to: 40, step: 0.1}}
  - {geometry: skew, rho1: {from: 0.1, to: 40, step: 0.1}}
method: kernel
trajectories: []
