# Default run: the paper's manipulator (Zein, Wenger, Chablat, Sections 3-4) and the second
# geometry of its Fig. 7; two slices of the first. Numbers are read as exact decimal text.
geometries:
  paper:  {A2x: 15.91, A3x: 0, A3y: 10, d1: 17.04, d2: 16.54, d3: 20.84}
  second: {A2x: 3, A3x: 1.1, A3y: 2.7, d1: 1.3, d2: 0.9, d3: 0.4}
slices:
  - {geometry: paper, rho1: 14.98}   # Table 1, Fig. 4
  - {geometry: paper, rho1: 17}      # Fig. 3
precision_digits: 90
# method: paper   # or kernel (the kernel-tangency route: degree 46, same Q)
# job_server: true   # the short slice jobs run in forks of one warm process (same artifacts, less start-up); false: each job its own process
# A non-singular change of assembly mode: a loop of radius 0.5 around cusp B (labels as in
# cusps.csv), with the contrast of a loop that encircles no cusp.
trajectories:
  - {geometry: paper, rho1: 14.98, cusp: B, radius: 0.5, contrast: true}
# Which assembly modes of a joint point reach which without a singularity (aspects and a
# planner): within leg strokes [10, 30] in the slice, and with all three legs moving.
connect:
  - {geometry: paper, rho1: 14.98, rho2: 20, rho3: 20, limits: [10, 30]}
  - {geometry: paper, rho1: 14.98, rho2: 20, rho3: 20, limits: [10, 30], motion: joint}
