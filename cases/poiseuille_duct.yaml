name: poiseuille_duct
description: >
  Start-up of Poiseuille flow in a square duct of side a, no-slip walls on four sides, periodic along x, fluid at
  rest driven by the body force F; steady centre velocity 0.0737 F a^2 / nu, Re = u_max a / nu = 0.0074. The
  centre-plane profiles and the flow rate against the series solution, in duct.csv and metrics.json.
params:
  a: 1.0e-3
  ny: 20          # particles across the duct
  nx: 12          # particles along the (periodic) duct: at least 5.5 h / dx
  nu: 1.0e-6
  F: 1.0e-4
  layers: 4       # wall rows: the kernel support (2 h = 4 dx)
dim: 3
dx: a / ny
kernel: {type: wendland_c2, h_over_dx: 2.0}
fluid: {rho0: 1000.0, c0: 0.01}
gravity: [F, 0.0, 0.0]
domain:
  lo: [0.0, -layers * a / ny, -layers * a / ny]
  hi: [nx * a / ny, a + layers * a / ny, a + layers * a / ny]
  periodic: [true, false, false]
geometry:
  fluid:
    - {lo: [0.0, 0.0, 0.0], hi: [nx * a / ny, a, a]}
  walls:
    - {lo: [0.0, -layers * a / ny, -layers * a / ny], hi: [nx * a / ny, 0.0, a + layers * a / ny]}
    - {lo: [0.0, a, -layers * a / ny], hi: [nx * a / ny, a + layers * a / ny, a + layers * a / ny]}
    - {lo: [0.0, 0.0, -layers * a / ny], hi: [nx * a / ny, a, 0.0]}
    - {lo: [0.0, 0.0, a], hi: [nx * a / ny, a, a + layers * a / ny]}
# the fluid's profile continued into the walls (slip/no_slip_extrapolated.py), as in cases/poiseuille.yaml
walls: {slip: no_slip_extrapolated}
viscosity: {model: morris, nu: nu}
reference: {U: 0.0737 * F * a**2 / nu, L: a}
probes: {duct: {a: a}}
time: {end: 0.5}
output:
  diagnostics_every: 50
  snapshot_interval: 0.25
  frame_interval: 0.05
  color_by: speed
  color_range: [0.0, 0.0737 * F * a**2 / nu]
