# Validation (make validate): the unconfined circular cylinder at Re = 100, periodic shedding.
# References: Strouhal number 0.164 (Williamson, Annu. Rev. Fluid Mech. 28 (1996) 477, the
# universal St-Re curve; Park, Kwon & Choi, KSME Int. J. 12 (1998) 1200: 0.165) and mean drag
# coefficient 1.33-1.35 (Park et al. 1998: 1.33; Henderson, Phys. Fluids 7 (1995) 2102: 1.35).
# Our intervals: St 0.160-0.170, C_D 1.30-1.40. D = 1, U = 1, nu = 0.01; domain 24 x 24 D
# (8 D upstream, slip side walls 12 D away: blockage 4 %), D / h = 16; the last 50 time units of
# 200 are measured.
name: cylinder-re100
dimension: 2
fluid: {density: 1, viscosity: 0.01}
time: {dt: 0.05, end: 200}
bodies:
  - name: cylinder
    density: 1
    shape: {ellipse: {length: 1, width: 1}, resolution: 256}
reference:
  body: cylinder
  initial: {position: [8, 11.97, 0]}   # 0.03 D off the centre line: shedding starts sooner
  dofs: {x: locked, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [384, 384]
    cell_size: 0.0625
    current: [1, 0, 0]
    boundaries: {x: [inlet, outlet], y: [slip, slip]}
output: {series_every: 5, checkpoint_every: 0}
