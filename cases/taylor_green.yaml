name: taylor_green
description: >
  Periodic 2-D Taylor-Green vortex, U = 1, L = 1, c0 = 10 U, Re = U L / nu = 100; velocity decays as
  exp(-2 nu k^2 t), k = 2 pi / L. Monaghan-Gingold viscosity with particle shifting (Sun et al. 2017): without
  shifting, particle disorder raises the decay rate by ~35 % by t = 2. L1/Linf velocity errors and the decay rate
  in taylor_green.csv and metrics.json.
params:
  L: 1.0
  U: 1.0
  Re: 100
  nx: 50
  h_over_dx: 2.0
dim: 2
dx: L / nx
kernel: {type: wendland_c2, h_over_dx: h_over_dx}
fluid: {rho0: 1.0, c0: 10 * U}
domain: {lo: [0.0, 0.0], hi: [L, L], periodic: [true, true]}
geometry:
  fluid:
    - {lo: [0.0, 0.0], hi: [L, L]}
initial: {type: taylor_green, U: U}
viscosity: {model: monaghan_gingold, nu: U * L / Re}
shifting: {type: sun2017}
reference: {U: U, L: L}
probes: {taylor_green: true}
time: {end: 2.0}
output:
  frame_interval: 0.05
  snapshot_interval: 0.5
  color_by: speed
  color_range: [0.0, U]
