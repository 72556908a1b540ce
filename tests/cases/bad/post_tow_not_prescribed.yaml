# post.tow must name a prescribed translation: here y is free.
name: bad
dimension: 2
time: {dt: 0.01, end: 1, period: 1}
bodies:
  - {name: foil, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
reference:
  body: foil
  dofs: {x: {prescribed: 0.1*t}, y: free, yaw: locked}
post:
  tow: y
