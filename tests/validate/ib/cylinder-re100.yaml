# Validation (make validate): the unconfined circular cylinder at Re = 100, periodic shedding.
# References: Strouhal number 0.164 (Williamson, Annu. Rev. Fluid Mech. 28 (1996) 477, the
# universal St-Re curve; Park, Kwon & Choi, KSME Int. J. 12 (1998) 1200: 0.165) and mean drag
# coefficient 1.33-1.35 (Park et al. 1998: 1.33; Henderson, Phys. Fluids 7 (1995) 2102: 1.35).
# Our intervals: St 0.160-0.170, C_D 1.30-1.40. D = 1, U = 1, nu = 0.01; domain 48 x 48 D
# (16 D upstream, slip side walls 24 D away: blockage 2.1 %), D / h = 16; t = 80-110 is measured
# (the shedding's amplitude is steady from t = 80 to 4 digits).
# Measured (2026-12-17), weighted projection (man fishkit-ib): St 0.1643, C_D 1.379 (4.2 min on 2
# threads); D / h = 12 and 8 (make validate runs them too): St 0.1625 and 0.1582, C_D 1.395 and
# 1.460; observed orders 1.54 (St) and 3.1 (C_D), extrapolated St 0.1675, C_D 1.369. The plain
# projection: St 0.1636, C_D 1.450; D / h = 12 and 8: St 0.1618 and 0.1575, C_D 1.480 and 1.550,
# extrapolated 0.1671 and 1.389. 24 x 24 D (8 D upstream, blockage 4 %, plain) gave St 0.1681,
# C_D 1.506.
name: cylinder-re100
dimension: 2
fluid: {density: 1, viscosity: 0.01}
time: {dt: 0.05, end: 110}
bodies:
  - name: cylinder
    density: 1
    shape: {ellipse: {length: 1, width: 1}, resolution: 256}
reference:
  body: cylinder
  initial: {position: [16, 23.97, 0]}   # 0.03 D off the centre line: shedding starts sooner
  dofs: {x: locked, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [768, 768]
    cell_size: 0.0625
    current: [1, 0, 0]
    boundaries: {x: [inlet, outlet], y: [slip, slip]}
    projection: weighted
output: {series_every: 5, checkpoint_every: 0}
