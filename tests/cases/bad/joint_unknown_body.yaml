# a joint names a body that does not exist (with a suggestion)
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: B1, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0}
joints:
  - {name: J1, parent: B0, child: B2, actuated: {angle: 0}}
