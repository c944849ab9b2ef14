extends: acoustic_decay.yaml
name: stress_acoustic_mach05
description: >
  Hard case: the periodic acoustic box at Mach 0.5 amplitude (strongly compressible: |rho - rho0| reaches
  0.58 rho0; the wave steepens into shocks) with Monaghan-Gingold + bulk viscosity. The bulk viscosity resolves
  the shocks: kappa = rho0 U h makes the cell Reynolds number rho0 U h / kappa = 1 (at kappa = 0.05 the shocks
  are thinner than h and the density leaves the band at t = 0.11). The energy-conjugate pressure gradient closes
  the budget (the symmetric form misses by 3 % at Mach 0.5, whatever dt).
params: {U: 0.5 * c0}
viscosity: {model: monaghan_gingold, nu: nu, bulk: {kappa: 1.0 * U * 2 * L / nx}}
pressure_gradient: conjugate
probes: {acoustic_decay: false}
stop_if: {density_deviation: 0.9}
output: {color_range: [0.5, 1.5]}
