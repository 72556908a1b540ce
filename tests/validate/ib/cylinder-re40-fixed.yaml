# Validation (make validate): the Galilean check's fixed half. A cylinder at rest in a uniform
# stream at Re = 40 (steady, two attached eddies); D = 1, U = 1, nu = 0.025; domain 64 x 48 D
# (16 D upstream, slip side walls 24 D from the axis: blockage 2.1 %), D / h = 16. Mean drag reference: 1.48-1.62 (Tritton, J. Fluid Mech. 6 (1959)
# 547, measured 1.57 +- 0.05 read from his Fig. 7; Dennis & Chang, J. Fluid Mech. 42 (1970) 471:
# 1.522; Fornberg, J. Fluid Mech. 98 (1980) 819: 1.498). Measured over t = 15-20.
# Measured (2026-12-17), weighted projection (man fishkit-ib): 1.583 here (59 s on 2 threads);
# the plain projection 1.606. The domain matters more than the cell size at this Reynolds number
# (plain): 36 x 16 D (blockage 6.3 %, 10 D upstream) gave 1.681 at D / h = 16 and 1.660 at
# D / h = 32; 96 x 96 D (blockage 1 %, 24 D upstream) gives 1.590 at D / h = 16.
# Not yet steady at t = 15-20 (2026-12-25, run to t = 80, five-unit means): 1.6093 over 10-15,
# 1.5835 over 15-20, 1.5703, 1.5630, 1.5587, 1.5561, then 1.5545 over 40-45 and 1.5518 over 75-80,
# still falling 1e-4 per five units; inside the interval either way, and nearer Dennis & Chang's
# 1.522 once steady. The window stays t = 15-20 because the towed case (the Galilean check) moves
# 1 D per unit through this domain and compares itself with this case at the same times; make
# validate also runs this file to t = 80 (cylinder-re40-steady) and checks the steady figure, the
# mean over t = 75-80.
name: cylinder-re40-fixed
dimension: 2
fluid: {density: 1, viscosity: 0.025}
time: {dt: 0.05, end: 20}
bodies:
  - name: cylinder
    density: 1
    shape: {ellipse: {length: 1, width: 1}, resolution: 256}
reference:
  body: cylinder
  initial: {position: [16, 24, 0]}
  dofs: {x: locked, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [1024, 768]
    cell_size: 0.0625
    current: [1, 0, 0]
    boundaries: {x: [inlet, outlet], y: [slip, slip]}
    projection: weighted
output: {series_every: 5, checkpoint_every: 0}
