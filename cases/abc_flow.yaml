name: abc_flow
description: >
  Arnold-Beltrami-Childress flow in a triply periodic cube of side 2 pi / k, U = 1, (A, B, C) = (1, 1, 1) U,
  Re = U / (nu k); an exact decaying solution of the incompressible Navier-Stokes equations (a Beltrami field: the
  advection is the gradient of |u|^2 / 2, taken up by p = p0 - rho |u|^2 / 2), u = u0 exp(-nu k^2 t). Morris
  viscosity with particle shifting (Sun et al. 2017), to t = 1 / (nu k^2). L1/Linf velocity errors and the decay
  rate in abc_flow.csv and metrics.json.
params:
  k: 1.0
  L: 2 * pi / k
  U: 1.0
  Re: 1.0          # U / (nu k)
  nx: 32
  h_over_dx: 2.0
dim: 3
dx: L / nx
kernel: {type: wendland_c2, h_over_dx: h_over_dx}
fluid: {rho0: 1.0, c0: 25 * U}  # 10 x the field's largest |u|, sqrt(6) U
domain: {lo: [0.0, 0.0, 0.0], hi: [L, L, L], periodic: [true, true, true]}
geometry:
  fluid:
    - {lo: [0.0, 0.0, 0.0], hi: [L, L, L]}
initial: {type: abc_flow, U: U}
viscosity: {model: morris, nu: U / (Re * k), renormalise: true}
shifting: {type: sun2017}
reference: {U: U, L: L}
probes: {abc_flow: true}
time: {end: Re / (U * k)}
output:
  frame_interval: 0.1
  snapshot_interval: 0.5
  color_by: speed
  color_range: [0.0, 2.5 * U]
