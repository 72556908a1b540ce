# Validation (make validate): the Galilean check's moving half. The cylinder of
# cylinder-re40-fixed.yaml towed at U = 1 in -x through still fluid, started impulsively as the
# stream there is: the body crosses the fixed grid (20 D in the run), so its surface moves through
# the cells. Its drag over t = 15-20 must be the fixed cylinder's, -F_x / F_x,fixed within 3 %
# (our interval: the two domains' ends differ, the towed one's closed ends are slip walls).
# Measured (2026-12-17), weighted projection: 0.9945 in the fixed case's 64 x 48 D; plain 0.994
# (0.996 in the former 36 x 16 D).
name: cylinder-re40-towed
dimension: 2
fluid: {density: 1, viscosity: 0.025}
time: {dt: 0.05, end: 20}
bodies:
  - name: cylinder
    density: 1
    shape: {ellipse: {length: 1, width: 1}, resolution: 256}
reference:
  body: cylinder
  initial: {position: [48, 24, 0]}
  dofs: {x: {prescribed: "48 - t"}, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [1024, 768]
    cell_size: 0.0625
    boundaries: {x: [slip, slip], y: [slip, slip]}
    projection: weighted
output: {series_every: 5, checkpoint_every: 0}
