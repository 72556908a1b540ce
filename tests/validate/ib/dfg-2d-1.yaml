# Validation (make validate): DFG benchmark 2D-1, steady flow past a cylinder in a channel at
# Re = 20 (Schaefer & Turek, "Benchmark computations of laminar flow around a cylinder", Notes on
# Numerical Fluid Mechanics 52 (1996) 547-566, Table 4: c_D 5.57-5.59, c_L 0.0104-0.0110,
# delta p 0.1172-0.1176). Channel 2.2 x 0.41 m (here 2.255 m long: 1408 cells of 0.41/256),
# cylinder D = 0.1 at (0.2, 0.2), parabolic inlet U_max = 0.3 (mean 0.2), nu = 1e-3, rho = 1;
# c = 2 F / (rho U_mean^2 D) = F / 0.002; delta p = p(0.15, 0.2) - p(0.25, 0.2).
# D / h = 62.4 (about 5 min on 2 cores; at 31.2, plain projection: c_D 5.606, c_L 0.0143, delta p
# 0.1160). Measured over t = 3.5-4 (steady). The weighted projection (man fishkit-ib), measured
# 2026-12-17: c_D 5.582, c_L 0.01070, delta p 0.11716 (plain: 5.5874, 0.010498, 0.11714). delta p
# misses by 0.03 %, and its measurement is uncertain by more than that: the surface pressure is
# extrapolated along the normal from outside the smoothed band (ib_check psurface, linear from
# 1.5 h and 2.5 h); from the same field a quadratic through 1.5, 2.5, 3.5 h gives 0.11760 and a
# cubic through 1.5-4.5 h 0.11776 (the profile is curved on the scale of the interval's width).
# On coarser grids (2026-12-18, weighted): delta p 0.11434 at D / h = 15.6 and 0.11602 at 31.2, so
# it rises through the interval slowly (observed order 0.56); extrapolated to h = 0 0.1183 (first
# order) or 0.1196 (the observed order): not a converged offset below the interval.
name: dfg-2d-1
dimension: 2
fluid: {density: 1, viscosity: 1.0e-3}
time: {dt: 0.01, end: 4}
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
