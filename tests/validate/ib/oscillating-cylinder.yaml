# Validation (make validate): a cylinder oscillating in line in fluid at rest, Re = U_max D / nu
# = 100, KC = U_max T / D = 5 (Duetsch, Durst, Becker & Lienhart, J. Fluid Mech. 360 (1998) 249):
# x(t) = -A sin(2 pi f t), A = KC D / (2 pi), f = U_max / (KC D). Their Morison coefficients,
# F = -(rho D / 2) C_d u|u| - rho (pi D^2 / 4) C_i du/dt, are C_d = 2.09 and C_i = 1.45 (their
# computation; the Stokes-Wang small-KC theory gives C_i = 1 + 4 / sqrt(pi beta) = 1.50 at beta =
# Re / KC = 20). Our intervals: +-5 %. D = 1, U_max = 1, nu = 0.01, rho = 1; domain 16 x 16 D,
# slip walls, D / h = 48; periods 2-4 of 4 are fitted.
# Measured (2026-12-17), weighted projection (man fishkit-ib): C_d 2.090, C_i 1.445; the plain
# projection C_d 2.156, C_i 1.444 (4.5 min on 2 threads; the weighted one 5.3 min). At
# D / h = 24 (plain): C_d 2.401, C_i 1.435 (32 x 32 D: 2.381, 1.429, so the walls are not what the
# coarse grid misses).
name: oscillating-cylinder
dimension: 2
fluid: {density: 1, viscosity: 0.01}
time: {dt: 0.02, end: 20}
params: {A: "5 / (2 * pi)", w: "2 * pi / 5"}
bodies:
  - name: cylinder
    density: 1
    shape: {ellipse: {length: 1, width: 1}, resolution: 256}
reference:
  body: cylinder
  initial: {position: [8, 8, 0]}
  dofs: {x: {prescribed: {law: sine, amplitude: "-A", omega: w, offset: 8}}, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [768, 768]
    cell_size: 0.0208333333333333333
    boundaries: {x: [slip, slip], y: [slip, slip]}
    projection: weighted
output: {series_every: 2, checkpoint_every: 0}
