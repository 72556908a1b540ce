# out of range: a shape whose mass properties overflow a double (was "internal error")
name: bad
dimension: 2
fluid: {density: 1000}
time: {dt: 0.01, end: 1}
bodies:
  - name: B0
    density: 1000
    shape: {ellipse: {length: 1e110, width: 1e100}}
reference: {body: B0}
