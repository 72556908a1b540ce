# a wave too steep for links of fixed length to follow by arc length
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: head, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: tail, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
joints:
  - name: hinge
    parent: head
    child: tail
    actuated:
      midline: {length: 0.08, period: 1.2, segments: 2, hinge: 1, amplitude: 0.2,
                fit: arc_length}
reference: {body: head}
