# names are identifiers
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: 0B, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: 0B}
