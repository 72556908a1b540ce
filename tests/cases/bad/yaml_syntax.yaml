# YAML syntax: an unclosed flow sequence
name: bad
dimension: 2
time: {dt: 0.01, end: [1, 2}
