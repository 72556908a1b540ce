# syntax error in a time function
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: B1, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference: {body: B0}
joints:
  - name: J1
    parent: B0
    child: B1
    actuated:
      angle: 0.5*sin(t
