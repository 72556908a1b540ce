# a 2D case with gravity along z (out of its plane) is refused
name: bad
dimension: 2
gravity: {enabled: true, buoyancy: false}
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0}
