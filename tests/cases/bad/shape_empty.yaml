# an empty shape would read as none: a body the fluid does not see
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0], shape: {}}
reference: {body: B0}
