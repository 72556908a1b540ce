# a case is a mapping, not a list
- name: bad
- dimension: 2
