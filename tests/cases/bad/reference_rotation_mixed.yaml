# a prescribed rotation beside a free one is refused
name: bad
dimension: 3
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference:
  body: B0
  dofs: {pitch: {prescribed: "0.1*sin(t)"}}
