# required key missing at the top level
name: bad
dimension: 2
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0}
