# a fluid section with a duplicate key
fluid:
  density: 1000
  density: 998
