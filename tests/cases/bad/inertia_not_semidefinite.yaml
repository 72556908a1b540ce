# not positive semi-definite, though every leading minor is (0, 0, 0): the yz block's is -3
name: bad
dimension: 3
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [0, 1, 1, 0, 0, 2]}
reference: {body: B0}
