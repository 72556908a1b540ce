# a joint may not take a body's name: series.csv names columns by both (B1.power would be the
# body's power into the fluid and the joint's power, two columns of one name)
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: B1, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
joints:
  - {name: B1, parent: B0, child: B1, origin: [1, 0, 0], axis: [0, 0, 1], actuated: {angle: "0.1*sin(t)"}}
reference: {body: B0}
