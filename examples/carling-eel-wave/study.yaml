# yaml-language-server: $schema=../../schemas/study.schema.json
#
# fishopt on the Navier-Stokes backend: the Carling eel (examples/carling-eel, cases.md section 2)
# with the amplitude and the wavelength of its midline wave free, searching for the wave that
# swims at least as fast as Carling's for the least consumed power, on the example's own grid
# (ib, h = l/107). README.md gives the result and its check on a finer grid.
name: carling-eel-wave
description: >
  Tail amplitude and wavelength of the eel's midline wave (the same for all seven hinges), for the
  least consumed power at no less mean forward speed than Carling's wave (amplitude 0.125 l,
  wavelength l) over periods 8-10 of a run from rest.
case: ../carling-eel/case.yaml
backend: ib
run:
  cycles: 10          # from rest, the ramp and the hold in the first period: the window of
  average: 3          # make validate's speed (periods 8-10; still 2 % a period faster, README.md)
  series_every: 5
parameters:
  - {name: amplitude, key: joints.0.actuated.midline.amplitude, lower: 0.06, upper: 0.2, initial: 0.125}
  - {name: wavelength, key: joints.0.actuated.midline.wavelength, lower: 0.6, upper: 1.6, initial: 1}
links:
  - {key: joints.1.actuated.midline.amplitude, parameter: amplitude}
  - {key: joints.2.actuated.midline.amplitude, parameter: amplitude}
  - {key: joints.3.actuated.midline.amplitude, parameter: amplitude}
  - {key: joints.4.actuated.midline.amplitude, parameter: amplitude}
  - {key: joints.5.actuated.midline.amplitude, parameter: amplitude}
  - {key: joints.6.actuated.midline.amplitude, parameter: amplitude}
  - {key: joints.1.actuated.midline.wavelength, parameter: wavelength}
  - {key: joints.2.actuated.midline.wavelength, parameter: wavelength}
  - {key: joints.3.actuated.midline.wavelength, parameter: wavelength}
  - {key: joints.4.actuated.midline.wavelength, parameter: wavelength}
  - {key: joints.5.actuated.midline.wavelength, parameter: wavelength}
  - {key: joints.6.actuated.midline.wavelength, parameter: wavelength}
objective: {metric: consumed_power, goal: minimise}
constraints:
  # Carling's wave in this very setting (the initial point): 0.0245381 m/s over periods 8-10,
  # measured 2026-12-25, rounded down in the 4th digit.
  - {metric: speed, min: 0.02453}
algorithm: {name: LN_COBYLA, starts: 2, xtol_rel: 1.0e-3}
budget: {evaluations: 80}
threads: 2
