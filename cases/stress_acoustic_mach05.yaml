extends: acoustic_decay.yaml
name: stress_acoustic_mach05
description: >
  Hard case: the periodic acoustic box at Mach 0.5 amplitude (strongly compressible, nonlinear steepening) with
  Monaghan-Gingold + bulk viscosity.
params: {U: 0.5 * c0}
viscosity: {model: monaghan_gingold, nu: nu, bulk: {kappa: 0.05}}
probes: {acoustic_decay: false}
stop_if: {density_deviation: 0.9}
output: {color_range: [0.5, 1.5]}
