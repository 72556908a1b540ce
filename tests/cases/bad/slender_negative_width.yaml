# out of range: a 2D slender segment whose width goes negative (the polygon cut itself, silently)
name: bad
dimension: 2
fluid: {density: 1000}
time: {dt: 0.01, end: 1}
bodies:
  - name: b
    density: 1000
    shape: {slender: {width: "0.01 - s", from: 0, to: 0.02}}
reference: {body: b}
