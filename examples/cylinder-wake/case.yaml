# yaml-language-server: $schema=../../schemas/case.schema.json
#
# The ib backend's first example: a fixed cylinder in a uniform stream at Re = 100 sheds a von
# Karman street. A small grid (D / h = 16, 16 x 8 D, slip side walls 4 D away: blockage 12.5 %)
# so the whole run takes under a minute on two cores; tests/validate/ib/cylinder-re100.yaml is
# the validated setting (48 x 48 D).
name: cylinder-wake
description: >
  A cylinder of 0.1 m held in a 0.1 m/s stream of water-like fluid (nu = 1e-4 m^2/s, Re 100),
  its drag and lift coefficients and the vorticity of its wake.
dimension: 2

fluid:
  density: 1000
  viscosity: 1.0e-4

time:
  dt: 0.02            # the backend's CFL limit (cfl 0.5) takes over when it is smaller
  end: 200            # 200 D/U: shedding is periodic from about 120 on

bodies:
  - name: cylinder
    density: 1000
    shape: {ellipse: {length: 0.1, width: 0.1}, resolution: 128}

reference:
  body: cylinder
  initial: {position: [0.4, 0.398, 0]}   # assumption: 0.02 D off the centre line, to start the shedding
  dofs: {x: locked, y: locked, yaw: locked}

backend: ib
backends:
  ib:
    cells: [256, 128]
    cell_size: 0.00625
    current: [0.1, 0, 0]
    boundaries: {x: [inlet, outlet], y: [slip, slip]}
    projection: weighted    # for a held body (man fishkit-ib): the viscous loads nearer the converged ones

output:
  series_every: 5
  fields_every: 250
