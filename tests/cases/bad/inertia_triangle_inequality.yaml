# a 3D body's principal moments: Izz = 3 > Ixx + Iyy = 2 is no mass distribution's
name: bad
dimension: 3
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 3, 0, 0, 0]}
reference: {body: B0}
