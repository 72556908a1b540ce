# out of order: a fin's ray angles that decrease (accepted silently before 2026-12-24)
name: bad
dimension: 3
fluid: {density: 1000}
time: {dt: 0.01, end: 1}
bodies:
  - name: fin
    density: 1000
    shape:
      fin: {root: [-0.005, 0.005], angles: [0.4, -0.4], length: 0.025, thickness: 0.001,
            root_direction: [0, 0, 1], ray_direction: [-1, 0, 0]}
reference: {body: fin}
