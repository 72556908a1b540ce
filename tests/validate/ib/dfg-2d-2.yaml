# Validation (make validate): DFG benchmark 2D-2, periodic vortex shedding behind a cylinder in a
# channel at Re = 100 (Schaefer & Turek 1996, Table 4: c_D,max 3.22-3.24, c_L,max 0.99-1.01,
# St 0.295-0.305). The 2D-1 channel and cylinder with U_max = 1.5 (mean 1): c = 2 F / (rho U^2 D)
# = F / 0.05, St = f D / U_mean = 0.1 f. Shedding starts by itself (the cylinder sits 0.005 below
# the channel's centre line); the last 2 s of 12 are measured. D / h = 31.2.
name: dfg-2d-2
dimension: 2
fluid: {density: 1, viscosity: 1.0e-3}
time: {dt: 0.01, end: 12}
bodies:
  - name: cylinder
    density: 1
    shape: {ellipse: {length: 0.1, width: 0.1}, resolution: 256}
reference:
  body: cylinder
  initial: {position: [0.2, 0.2, 0]}
  dofs: {x: locked, y: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [704, 128]
    cell_size: 0.003203125
    inlet_velocity: [1.5, 0, 0]
    inlet_profile: parabolic
    boundaries: {x: [inlet, outlet], y: [wall, wall]}
output: {series_every: 5, checkpoint_every: 0}
