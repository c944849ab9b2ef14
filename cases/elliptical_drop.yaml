name: elliptical_drop
description: >
  Monaghan 1994 rotating-stretching drop: a disc of radius R with u = -A0 x, v = A0 y and p = rho0 A0^2 (R^2 -
  r^2) / 2 stretches into an ellipse; semi-axes against the ODE da/dt = -A a, dA/dt = A^2 (a^2 - b^2) / (a^2 + b^2)
  (PySPH's set-up: R = 1, A0 = 100, c0 = 1400, t = 0.0076 s), in semi_axes.csv and metrics.json.
params:
  R: 1.0
  A0: 100.0
  R_over_dx: 40
dim: 2
dx: R / R_over_dx
kernel: {type: wendland_c2, h_over_dx: 2.0}
fluid: {rho0: 1.0, c0: 1400.0}
domain: {lo: [-3 * R, -3 * R], hi: [3 * R, 3 * R]}
geometry:
  fluid:
    - {lo: [-R, -R], hi: [R, R], shape: ellipse}
initial: {type: elliptical_drop, U: A0}
viscosity: {model: artificial, alpha: 0.02}
reference: {U: A0 * R, L: R}
probes: {elliptical_drop: true}
time: {end: 0.0076}
output:
  diagnostics_every: 20
  frame_interval: 0.0004
  color_by: pressure
  color_range: [0.0, 0.5 * A0**2 * R**2]
