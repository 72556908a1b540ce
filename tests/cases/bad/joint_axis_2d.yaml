# in 2D every joint turns about z
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: B1, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0}
joints:
  - {name: J1, parent: B0, child: B1, axis: [1, 0, 0], actuated: {angle: 0}}
