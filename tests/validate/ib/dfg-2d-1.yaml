# Validation (make validate): DFG benchmark 2D-1, steady flow past a cylinder in a channel at
# Re = 20 (Schaefer & Turek, "Benchmark computations of laminar flow around a cylinder", Notes on
# Numerical Fluid Mechanics 52 (1996) 547-566, Table 4: c_D 5.57-5.59, c_L 0.0104-0.0110,
# delta p 0.1172-0.1176). Channel 2.2 x 0.41 m (here 2.255 m long: 1408 cells of 0.41/256),
# cylinder D = 0.1 at (0.2, 0.2), parabolic inlet U_max = 0.3 (mean 0.2), nu = 1e-3, rho = 1;
# c = 2 F / (rho U_mean^2 D) = F / 0.002; delta p = p(0.15, 0.2) - p(0.25, 0.2).
# D / h = 62.4 (about 5 min on 2 cores; at 31.2, plain projection: c_D 5.606, c_L 0.0143, delta p
# 0.1160, at t = 4). Measured over t = 9-10, where the flow is steady (since 2026-12-25: the
# half-second means of c_L over t = 8-10 within 2e-5 of each other, c_D's within 1e-5): c_D 5.5810,
# c_L 0.012325, delta p 0.117153 (weighted projection, 2026-12-25).
# c_L misses by the cylinder's place within its cell (measured 2026-12-25). The lift is a small
# difference of the two sides' forces (0.2 % of the drag), and the grid's error in it is periodic
# in where the cylinder sits in a cell. Moved up by k h / 8, k = 0..8 (one cell), at D / h = 62.4
# (t = 7-8): c_L 0.012325, 0.010113, 0.007954, 0.006556, 0.006872, 0.008622, 0.010292, 0.010419,
# 0.008891; less the line through k = 0 and 8 (the lift's own change as the cylinder nears the
# axis: -2.1 per m) that is a periodic part of +-0.0028 about a mean of 0.010646, inside the
# interval. At D / h = 31.2 (t = 9-10) the same sweep gives +-0.012 (more than c_L itself: one
# position reads -0.0043 to 0.0179) about 0.010560: a quarter of it at twice the grid, second
# order, and the mean the same to 1 %. c_D's periodic part is +-0.0048 at 62.4 and +-0.006 at 31.2
# (means 5.5776 and 5.5780), delta p's +-0.00003 at 62.4. Moved along x instead (31.2), c_L's
# periodic part is a tenth of the y one (+-0.001) and c_D's +-0.0006, but delta p's is +-0.0005
# (the points moved with the cylinder; a swing 2.5 times the interval's width) about 0.11577
# (0.11602 at this one position); at 62.4 (quarter cells, t = 7-8) +-0.00035 about 0.11681, 0.3 %
# below the interval, where this one position reads 0.117153. Quarter cells (k = 0, 2, .., 8) give
# the same means as eighths to 1e-5 (31.2: c_L 0.010565, c_D 5.5780, delta p 0.11577; 62.4: c_L
# 0.010648).
# make validate checks the means at D / h = 31.2 (tests/CMakeLists.txt, dfg-2d-1-over-y
# for c_D and c_L, dfg-2d-1-over-x for delta p). At this one position c_L is not monotone in the
# grid either (0.00575, 0.01493, 0.01233 at D / h = 15.6, 31.2, 62.4, t = 9-10): the cylinder's
# place in its cell changes with h (0.2 / h = 31.2, 62.4, 124.9 cells).
# Until 2026-12-25 this case ran to t = 4 and measured over t = 3.5-4, which its comment called
# steady, but c_L was still in a damped oscillation there (its half-second means 0.0159, 0.0156,
# 0.0120, 0.0106 over t = 2.4-4, then 0.0119, 0.0129, 0.0125, 0.0121 over t = 4-6): it read
# 0.010702, inside the interval (delta p 0.117159, c_D 5.5820). The weighted projection at t = 4,
# measured 2026-12-17: c_D 5.582, c_L 0.01070, delta p 0.11716 (plain: 5.5874, 0.010498, 0.11714).
# The steady delta p misses by 0.04 %, and its measurement is uncertain by more than that: the
# surface pressure is extrapolated along the normal from outside the smoothed band (ib_check
# psurface, linear from 1.5 h and 2.5 h); from the same field a quadratic through 1.5, 2.5, 3.5 h
# gives 0.11760 and a cubic through 1.5-4.5 h 0.11776 (the profile is curved on the scale of the
# interval's width). On coarser grids (2026-12-18, weighted): delta p 0.11434 at D / h = 15.6 and
# 0.11602 at 31.2, so it rose towards the interval (observed order 0.56), but at D / h = 124.8
# (2816 x 512, 33 min on 2 cores, t = 4, not run by make validate; 2026-12-25) it is 0.11705, c_D
# 5.5792 and c_L 0.00762 (c_L at t = 4 a transient, as above; delta p and c_D move by 1e-5 and 1e-3
# from t = 4 to 10 at 62.4): delta p levels off about 0.1171, 0.1 % below the interval, an offset
# of this reading rather than a step still to come (the extrapolations from the three coarser
# grids, 0.1183 at first order and 0.1196 at the observed order, overshoot).
name: dfg-2d-1
dimension: 2
fluid: {density: 1, viscosity: 1.0e-3}
time: {dt: 0.01, end: 10}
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
    cells: [1408, 256]
    cell_size: 0.0016015625
    inlet_velocity: [0.3, 0, 0]
    inlet_profile: parabolic
    boundaries: {x: [inlet, outlet], y: [wall, wall]}
    fields: [pressure, mask]
    projection: weighted
output: {series_every: 10, fields_every: 4000, checkpoint_every: 0}
