# Validation (make validate): a sphere at rest in a uniform stream at Re = 100 (steady,
# axisymmetric wake). Drag coefficient C_D = 2 F / (rho U^2 pi D^2 / 4): 1.087 (Johnson & Patel,
# J. Fluid Mech. 378 (1999) 19, Table 1); Fornberg (J. Fluid Mech. 190 (1988) 471): 1.085.
# Our interval: 1.05-1.13. D = 1, U = 1, nu = 0.01; domain 14.4 x 11.2 x 11.2 D (4 D upstream, slip
# sides: blockage 0.6 %), D / h = 10; measured over t = 25-30. 144 x 112 x 112 cells halve four
# times (to 9 x 7 x 7) for the multigrid (an earlier 140 x 70 x 70 halved only once and left a
# 70 x 35 x 35 coarsest grid to conjugate gradients, 75 % of the run).
# The sides' distance (2026-12-17, D / h = 10, weighted, t = 25-30): C_D 1.2428, 1.2075, 1.1989 and
# 1.1979 for a domain 4.8, 7.2, 11.2 and 14.4 D wide (blockage 3.4, 1.5, 0.6, 0.4 %); 11.2 D is
# within 0.1 % of 14.4 D, while 7.2 D (this case until then) was 0.8 % high.
# In this domain (make validate, 2026-12-17): C_D 1.1989 at D / h = 10 (182 s on 2 threads, beside
# other runs); 1.1296 at D / h = 20 (t = 12-15; its rows there 1.1291-1.1304, so inside the
# interval by less than its own spread in that window; 39 min on 2 threads beside other runs),
# extrapolated at first order from the two grids' t = 12-15 means (1.2006, 1.1296) 1.0587. Rerun
# after the fused multigrid sweep (the 3D smoother's rounding moved): D / h = 10 the same to 15
# digits, D / h = 20 and the extrapolation to 5 (1.12963, 1.05867); 180 s and 21.4 min on 2 threads.
# Measured before that (2026-12-17, 7.2 D wide), weighted projection (man fishkit-ib): C_D 1.2075 at
# D / h = 10 (69 s on 2 threads); 1.1366 at D / h = 20 (t = 12-15, where D / h = 10 gives 1.2089),
# extrapolated at first order 1.064. The plain projection (order 0, 7.2 D wide): C_D 1.2394 at D / h
# = 10 (72 s on 2 threads); 1.1548 at D / h = 20 (288 x 144 x 144, t = 12-15, where D / h = 10 gives
# 1.2411: 11 min to t = 15): first order, and extrapolated at first order 1.069, inside the interval
# (with the order 1.4 the unconfined cylinder's three grids show: 1.103). bdim_order 1 at D / h = 10
# (7.2 D wide): 1.163 (74 s). make validate also runs D / h = 20 to t = 15 (sphere-re100-fine) and
# reports that extrapolation. Weighted with bdim_order 1 (not what this case runs: on the DFG 2D-2
# cylinder it takes c_L,max further from its interval, see dfg-2d-2.yaml), 7.2 D wide: 1.1331 at D /
# h = 10 and 1.0946 at 20 (t = 12-15).
name: sphere-re100
dimension: 3
fluid: {density: 1, viscosity: 0.01}
time: {dt: 0.05, end: 30}
bodies:
  - name: sphere
    density: 1
    shape: {ellipsoid: {length: 1, width: 1, height: 1}}
reference:
  body: sphere
  initial: {position: [4, 5.6, 5.6]}
  dofs: {x: locked, y: locked, z: locked, roll: locked, pitch: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [144, 112, 112]
    cell_size: 0.1
    current: [1, 0, 0]
    boundaries: {x: [inlet, outlet], y: [slip, slip], z: [slip, slip]}
    projection: weighted
output: {series_every: 5, checkpoint_every: 0}
