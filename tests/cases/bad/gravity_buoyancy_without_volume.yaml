# buoyancy needs every body's volume
name: bad
dimension: 3
gravity: {enabled: true}
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0], volume: 0.001}
  - {name: B1, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
joints:
  - {name: J1, parent: B0, child: B1, type: fixed}
reference: {body: B0}
