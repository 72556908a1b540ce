# mass properties are needed until fishmesh computes them
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: B0, shape: {ellipse: {length: 1, width: 0.1}}}
reference: {body: B0}
