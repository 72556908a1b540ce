include: cycle_a.yaml
