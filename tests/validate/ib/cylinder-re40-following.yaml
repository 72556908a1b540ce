# Validation (make validate): the towed cylinder of cylinder-re40-towed.yaml in a domain that
# follows it (ib.follow: the grid translates with the body, the ALE convection term), inlet ahead
# (still water: velocity 0), outlet behind: 24 x 16 D with the fixed case's 10 D ahead, where the
# towed cylinder's fixed grid needed 36 D. Drag over t = 15-20 against the fixed cylinder's:
# within 3 %. (With only 4 D ahead the drag came out 9 % high: the inlet's blockage.)
name: cylinder-re40-following
dimension: 2
fluid: {density: 1, viscosity: 0.025}
time: {dt: 0.05, end: 20}
bodies:
  - name: cylinder
    density: 1
    shape: {ellipse: {length: 1, width: 1}, resolution: 256}
reference:
  body: cylinder
  initial: {position: [10, 8, 0]}
  dofs: {x: {prescribed: "10 - t"}, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [384, 256]
    cell_size: 0.0625
    follow: true
    boundaries: {x: [inlet, outlet], y: [slip, slip]}
output: {series_every: 5, checkpoint_every: 0}
