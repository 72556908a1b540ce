# a 2D case cannot free an out-of-plane DOF
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0, dofs: {z: free}}
