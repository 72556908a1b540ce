# make bench: the ib backend's 3D benchmark, 128 x 64 x 64 cells, a sphere (D = 16 h) oscillating
# across a stream at Re 100 (bench/ib_bench.cpp times it).
name: ib-bench-3d
dimension: 3
fluid: {density: 1000, viscosity: 1.0e-3}
time: {dt: 0.01, end: 100}
bodies:
  - name: sphere
    density: 1000
    shape: {ellipsoid: {length: 0.1, width: 0.1, height: 0.1}}
reference:
  body: sphere
  initial: {position: [0.2, 0.2, 0.2]}
  dofs: {x: locked, y: {prescribed: {law: sine, amplitude: 0.02, omega: 3, offset: 0.2}}, z: locked, roll: locked, pitch: locked, yaw: locked}
backend: ib
backends:
  ib:
    cells: [128, 64, 64]
    cell_size: 0.00625
    current: [1, 0, 0]
output: {checkpoint_every: 0}
