# The record search at full size: the record of the 1000-geometry maximum-cusp study (m1_318,
# 12 certified cusps at rho1 = 28.56) and 11 seeded random starts, each looked at on 12 slices
# of rho1 in [0.05, 50], then in each of 2 batches (one per core) a climb from its best start:
# 90 designs in all (about 30 minutes), each batch job capped at 40 minutes of wall time.
geometries:
  m1_318: {A2x: "13.41", A3x: "10.46", A3y: "2.4", d1: "19.43", d2: "13.2", d3: "20.46"}
record: {seed: 1, starts: 11, include: [m1_318], designs: 90, minutes: 40, slices: 12,
         step: 0.03, batches: 2}
slices: []
sweeps: []
trajectories: []
