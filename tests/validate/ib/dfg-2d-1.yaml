# Validation (make validate): DFG benchmark 2D-1, steady flow past a cylinder in a channel at
# Re = 20 (Schaefer & Turek, "Benchmark computations of laminar flow around a cylinder", Notes on
# Numerical Fluid Mechanics 52 (1996) 547-566, Table 4: c_D 5.57-5.59, c_L 0.0104-0.0110,
# delta p 0.1172-0.1176). Channel 2.2 x 0.41 m (here 2.255 m long: 1408 cells of 0.41/256),
# cylinder D = 0.1 at (0.2, 0.2), parabolic inlet U_max = 0.3 (mean 0.2), nu = 1e-3, rho = 1;
# c = 2 F / (rho U_mean^2 D) = F / 0.002; delta p = p(0.15, 0.2) - p(0.25, 0.2).
# D / h = 62.4 (about 5 min on 2 cores; at 31.2, plain projection: c_D 5.606, c_L 0.0143, delta p
# 0.1160, at t = 4). Measured over t = 9-10, where the flow is steady (since 2026-12-25: the
# half-second means of c_L over t = 8-10 within 2e-5 of each other, c_D's within 1e-5). Until then
# this case ran to t = 4 and measured over t = 3.5-4, which its comment called steady, but c_L was
# still in a damped oscillation there (its half-second means 0.0159, 0.0156, 0.0120, 0.0106 over
# t = 2.4-4, then 0.0119, 0.0129, 0.0125, 0.0121 over t = 4-6): it read 0.01070, inside the
# interval, where the steady flow gives 0.01233, 12 % above it. The steady figures (weighted
# projection, man fishkit-ib, 2026-12-25): c_D 5.5810, c_L 0.012325, delta p 0.11715 (at t = 4:
# 5.5820, 0.010702, 0.117159). The weighted projection at t = 4, measured 2026-12-17: c_D 5.582,
# c_L 0.01070, delta p 0.11716 (plain: 5.5874, 0.010498, 0.11714). The steady delta p
# misses by 0.04 %, and its measurement is uncertain by more than that: the surface pressure is
# extrapolated along the normal from outside the smoothed band (ib_check psurface, linear from
# 1.5 h and 2.5 h); from the same field a quadratic through 1.5, 2.5, 3.5 h gives 0.11760 and a
# cubic through 1.5-4.5 h 0.11776 (the profile is curved on the scale of the interval's width).
# On coarser grids (2026-12-18, weighted): delta p 0.11434 at D / h = 15.6 and 0.11602 at 31.2, so
# it rose towards the interval (observed order 0.56), but at D / h = 124.8 (2816 x 512, 33 min on
# 2 cores, t = 4, not run by make validate; 2026-12-25) it is 0.11705, c_D 5.5792 and c_L 0.00762
# (c_L at t = 4 a transient, as above; delta p and c_D move by 1e-5 and 1e-3 from t = 4 to 10 at
# 62.4): delta p levels off about 0.1171, 0.1 % below the interval, an offset of this reading
# rather than a step still to come (the extrapolations from the three coarser grids, 0.1183 at
# first order and 0.1196 at the observed order, overshoot).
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
