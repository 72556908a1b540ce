# out of range: a shape whose volume overflows a double (was "encloses no positive volume")
name: bad
dimension: 2
fluid: {density: 1000}
time: {dt: 0.01, end: 1}
bodies:
  - name: B0
    density: 1000
    shape: {ellipse: {length: 1e200, width: 1e200}}
reference: {body: B0}
