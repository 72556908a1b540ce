# make bench: the ib backend's 2D benchmark, 512 x 256 cells, a cylinder (D = 32 h) oscillating
# across a stream at Re 200 (bench/ib_bench.cpp times it).
name: ib-bench-2d
dimension: 2
fluid: {density: 1000, viscosity: 5.0e-4}
time: {dt: 0.01, end: 100}
bodies:
  - name: cylinder
    density: 1000
    shape: {ellipse: {length: 0.1, width: 0.1}, resolution: 200}
reference:
  body: cylinder
  initial: {position: [0.4, 0.4, 0]}
  dofs: {x: locked, y: {prescribed: {law: sine, amplitude: 0.05, omega: 3, offset: 0.4}}, yaw: locked}
backend: ib
backends:
  ib:
    cells: [512, 256]
    cell_size: 0.003125
    current: [1, 0, 0]
output: {checkpoint_every: 0}
