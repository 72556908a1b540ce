# required key missing in a section
name: bad
dimension: 2
time: {dt: 0.01}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0}
