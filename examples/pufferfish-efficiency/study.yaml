# yaml-language-server: $schema=../../schemas/study.schema.json
#
# fishopt: the flexible-fin pufferfish (thesis Ch. 5, Case 2; examples/pufferfish-flexible) with its
# fin laws scaled and shifted, searching for the largest Froude efficiency at no more consumed
# power than Case 2's own, on the reduced-order hydro backend. README.md gives the result.
name: pufferfish-efficiency
description: >
  Fin amplitude gains and phase shifts of the dorsal and anal fins (kept equal, as the fish's two
  median fins are paired in the thesis) and of the caudal fin, for the best Froude efficiency
  at P_c no higher than Case 2's.
case: ../pufferfish-flexible/case.yaml
backend: hydro
set:
  # Coarser fin meshes for speed (examples/README.md: U 1.00 BL/s vs 1.02 at the default mesh).
  - bodies.dorsal.shape.resolution=8
  - bodies.anal.shape.resolution=8
  - bodies.caudal.shape.resolution=8
  # For `fishopt --verify-with ib` only (hydro ignores it): the coarse Navier-Stokes grid of
  # examples/pufferfish-flexible/README.md, 96 x 48 x 48 cells of 4 mm following the fish.
  - backends.ib.cells=[96, 48, 48]
  - backends.ib.cell_size=0.004
  - backends.ib.origin=[-0.2, -0.096, -0.096]
  - backends.ib.follow=true
  - "backends.ib.boundaries={x: [pressure, inlet], y: [slip, slip], z: [slip, slip]}"
run:
  cycles: 10          # from rest; Case 2 on hydro is quasi-steady after about 12 cycles (within
  average: 3          # 1 % a cycle); its cycles 8-10 swim at 92-97 % of the quasi-steady speed
  series_every: 5     # 100 rows a period: the flexible fins' consumed power, the power their
                      # deformation puts into the fluid, comes with each row (the backend's power)
  axis: heading       # speeds and forces along the fish's own axis (it turns a little)
parameters:
  - {name: gain_dorsal, key: params.gain_dorsal, lower: 0.3, upper: 1.5, initial: 1}
  - {name: shift_dorsal, key: params.shift_dorsal, lower: -3.1416, upper: 3.1416, initial: 0}
  - {name: gain_caudal, key: params.gain_caudal, lower: 0.3, upper: 2.0, initial: 1}
  - {name: shift_caudal, key: params.shift_caudal, lower: -3.1416, upper: 3.1416, initial: 0}
links:
  - {key: params.gain_anal, parameter: gain_dorsal}
  - {key: params.shift_anal, parameter: shift_dorsal}
objective: {metric: froude_efficiency, goal: maximise}
constraints:
  # Case 2's own consumed power in this very setting (the initial point: gains 1, shifts 0):
  # 3.86587 mW measured on 2026-12-15, rounded up in the 4th digit. COBYLA closes on an active
  # constraint from either side: a point within a millionth of a milliwatt of the bound (1e-9 W)
  # counts as meeting it (start 1 ends 2e-11 W over it).
  - {metric: consumed_power, max: 3.866e-3, tolerance: 1.0e-9}
algorithm: {name: LN_COBYLA, starts: 2, xtol_rel: 1.0e-3}
budget: {evaluations: 200}
threads: 2
