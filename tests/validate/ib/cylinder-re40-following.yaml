# Validation (make validate): the towed cylinder of cylinder-re40-towed.yaml in a domain that
# follows it (ib.follow: the grid translates with the body, the ALE convection term), inlet ahead
# (still water: velocity 0), outlet behind: the fixed case's 64 x 48 D with its 16 D ahead, now
# moving with the body. Drag over t = 15-20 against the fixed cylinder's:
# within 3 %. (With only 4 D ahead the drag came out 9 % high: the inlet's blockage.)
# Measured (2026-12-17): 1.000 (weighted projection, as the fixed case; plain 1.000).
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
  initial: {position: [16, 24, 0]}
  dofs: {x: {prescribed: "16 - t"}, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [1024, 768]
    cell_size: 0.0625
    follow: true
    boundaries: {x: [inlet, outlet], y: [slip, slip]}
    projection: weighted
output: {series_every: 5, checkpoint_every: 0}
