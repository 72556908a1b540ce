# a section for a backend whose plugin was refused: the case says why, not "unknown key"
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0}
backend: vacuum
backends:
  abi_mismatch: {}
