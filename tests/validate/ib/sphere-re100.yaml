# Validation (make validate): a sphere at rest in a uniform stream at Re = 100 (steady,
# axisymmetric wake). Drag coefficient C_D = 2 F / (rho U^2 pi D^2 / 4): 1.087 (Johnson & Patel,
# J. Fluid Mech. 378 (1999) 19, Table 1); Fornberg (J. Fluid Mech. 190 (1988) 471): 1.085.
# Our interval: 1.05-1.13. D = 1, U = 1, nu = 0.01; domain 14 x 7 x 7 D (4 D upstream, slip sides:
# blockage 1.6 %), D / h = 10; measured over t = 25-30.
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
  initial: {position: [4, 3.5, 3.5]}
  dofs: {x: locked, y: locked, z: locked, roll: locked, pitch: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [140, 70, 70]
    cell_size: 0.1
    current: [1, 0, 0]
    boundaries: {x: [inlet, outlet], y: [slip, slip], z: [slip, slip]}
output: {series_every: 5, checkpoint_every: 0}
