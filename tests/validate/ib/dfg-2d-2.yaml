# Validation (make validate): DFG benchmark 2D-2, periodic vortex shedding behind a cylinder in a
# channel at Re = 100 (Schaefer & Turek 1996, Table 4: c_D,max 3.22-3.24, c_L,max 0.99-1.01,
# St 0.295-0.305). The 2D-1 channel and cylinder with U_max = 1.5 (mean 1): c = 2 F / (rho U^2 D)
# = F / 0.05, St = f D / U_mean = 0.1 f. Shedding starts by itself (the cylinder sits 0.005 below
# the channel's centre line); t = 5-7 is measured (the shedding's amplitude is steady from t = 5
# to 4 digits). D / h = 31.2.
# Measured (2026-12-17), weighted projection (man fishkit-ib): c_D,max 3.277, c_L,max 1.0041, St
# 0.2999 (112 s on 2 threads); D / h = 15.6: 3.370, 0.846, 0.2956 (c_L,max far from the asymptotic
# range there, so the two-grid extrapolations are not estimates of the converged value). The plain
# projection: 3.420, 1.105, 0.2974; at D / h = 15.6 3.608, 1.009, 0.2918. The time step: with the
# weighted projection at CFL 0.25 (D / h = 31.2) 3.300, 1.0149, 0.2989 (so the time step is not
# what keeps c_D,max 1.4 % high); with the plain one at CFL 0.25 and 0.125 c_D,max 3.375 and 3.355,
# c_L,max 1.071 and 1.051, St unchanged (the splitting of immersion and projection about first
# order in time near the body). D / h = 62.4 (1408 x 256, weighted, 18 min on 2 threads, not run
# by make validate): c_D,max 3.233 (inside), c_L,max 0.9870 (0.3 % below), St 0.3016; on the three
# grids c_D,max converges at the observed order 1.07 towards 3.193 (Richardson), c_L,max is not
# monotone (0.846, 1.004, 0.987), St at order 1.33 towards 0.3027. bdim_order 1 (weighted):
# c_D,max 3.161 at both D / h = 15.6 and 31.2, c_L,max 0.701 and 0.902, St 0.3025, 0.3039.
# The time step again (2026-12-18, weighted): at D / h = 31.2 and CFL 0.125 c_D,max 3.3165,
# c_L,max 1.0205, St 0.2983 (with 0.5 and 0.25 above: not converged in dt, moving away from the
# interval); at D / h = 15.6 and CFL 0.5 / 0.25 / 0.125 c_D,max 3.3697 / 3.3863 / 3.3853, c_L,max
# 0.846 / 0.825 / 0.796. So the CFL-0.5 figures checked here carry a time-step error of a few
# hundredths in c_D,max that changes with the grid, and the three-grid Richardson value above
# mixes it in.
# The cylinder's place within its cell (2026-12-25, as for 2D-1: dfg-2d-1.yaml): moved up by
# k h / 8, k = 0..8 (one cell), c_L,max reads 1.0044, 0.9934, 0.9659, 0.9423, 0.9457, 0.9713,
# 0.9998, 1.0120, 1.0177, c_D,max 3.2333 to 3.2784, St 0.29984 to 0.30088. Less the line through
# k = 0 and 8, c_L,max has a periodic part of +-0.034 (three times the interval's half width) about
# a mean of 0.9736, 1.7 % below the interval, where this one position reads 1.0044 inside it;
# c_D,max +-0.022 about 3.2568 (0.5 % above), St 0.3004. So c_L,max's pass at D / h = 31.2 is this
# position's, and its non-monotone grid sequence above (0.846, 1.004, 0.987) is in part the
# cylinder's place in its cell changing with the grid. Quarter cells (k = 0, 2, .., 8) give the
# same means to 0.05 % (3.2574, 0.97396, 0.30040): make validate checks those
# (tests/CMakeLists.txt, dfg-2d-2-over-y).
name: dfg-2d-2
dimension: 2
fluid: {density: 1, viscosity: 1.0e-3}
time: {dt: 0.01, end: 7}
bodies:
  - name: cylinder
    density: 1
    shape: {ellipse: {length: 0.1, width: 0.1}, resolution: 256}
reference:
  body: cylinder
  initial: {position: [0.2, 0.2, 0]}
  dofs: {x: locked, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [704, 128]
    cell_size: 0.003203125
    inlet_velocity: [1.5, 0, 0]
    inlet_profile: parabolic
    boundaries: {x: [inlet, outlet], y: [wall, wall]}
    projection: weighted
output: {series_every: 5, checkpoint_every: 0}
