name: decelerating_channel
description: >
  The seed's decelerating-accelerating channel (Avalos et al. 2020 bulk term, "Verification. 2D. Unidirectional
  flow"): u = U0 cosh(b x) / cosh(b x0) sin(pi y / L) exp(-nu alpha^2 k^2 t), rho = rho0 cosh(b x0) / cosh(b x),
  driven by the exact body force; Re = U0 L / nu = 50, Ma = U0 / c0 = 0.5, sigma = lambda' / nu. The kinetic
  energy decays at 2 nu alpha^2 k^2, alpha^2 = (sigma + 2) / (sigma + 3). A Lagrangian variant of the talk's
  open pipe: x periodic over 2 X, buffer zones |x| > x0 held at the exact flow, measured in |x| < x0 - B; y
  periodic over 2 L (the flow's mirror image instead of plates). Monaghan-Gingold + bulk term in the kinematic
  form (nu and lambda' constant). Decay rate and L2 velocity error in channel_decay.csv and metrics.json.
params:
  L: 1.0
  U0: 1.0
  rho0: 1.0
  Re: 50
  Ma: 0.5
  sigma: 1.0
  b_x0: 0.5
  ny: 40
  h_over_dx: 3.0
  nu: U0 * L / Re
  b: pi / L / sqrt((sigma + 2) * (sigma + 3))
  x0: b_x0 / b
  dx: L / ny
  B: 2 * h_over_dx * dx
  X: ceil((x0 + B) / dx) * dx
dim: 2
dx: dx
kernel: {type: wendland_c2, h_over_dx: h_over_dx}
fluid: {rho0: rho0, c0: U0 / Ma, p_b: 0.2 * rho0 * (U0 / Ma)**2}
domain: {lo: ["-X", 0.0], hi: [X, 2 * L], periodic: [true, true]}
geometry:
  fluid:
    - {lo: ["-X", 0.0], hi: [X, 2 * L]}
body_force: {type: decelerating_channel, U0: U0, L: L, x0: x0, nu: nu, sigma: sigma}
initial: {type: decelerating_channel}
relaxation: {interior: ["-x0", x0]}
viscosity: {model: monaghan_gingold, nu: nu, form: kinematic, bulk: {lambda: sigma * nu * rho0}}
pressure_gradient: conjugate
reference: {U: U0, L: L}
probes: {channel_decay: {interior: ["-(x0 - B)", x0 - B]}}
stop_if: {density_deviation: 0.3}
time: {end: 2.0}
output:
  frame_interval: 0.1
  snapshot_interval: 1.0
  color_by: speed
  color_range: [0.0, U0]
