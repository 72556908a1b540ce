# a mapping where a list is expected
name: bad
dimension: 2
time: {dt: 0.01, end: 1}
bodies: {name: B0, mass: 1}
reference: {body: B0}
