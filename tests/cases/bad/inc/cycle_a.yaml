include: cycle_b.yaml
