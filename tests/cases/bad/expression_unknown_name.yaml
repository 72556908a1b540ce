# unknown name in an expression
params:
  T: 1.2
name: bad
dimension: 2
time: {dt: "T/N", end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0}
