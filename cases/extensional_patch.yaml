name: extensional_patch
description: >
  Free 2-D square patch in pure extension, u = A0 x, v = -A0 y (Colagrossi et al. 2011; the seed's section 5).
  The exact viscous force is zero and the exact dissipation 4 mu A0^2 |Omega|; metrics.json records the SPH
  dissipation against it (MG converges to it, Morris to half of it) and the surface force, which grows like 1/h.
params:
  L: 1.0          # patch side (m)
  n: 40           # particles per side
  A0: 1.0         # strain rate (1/s)
  nu: 0.01
dim: 2
precision: f64
dx: L / n
kernel: {type: wendland_c2, h_over_dx: 2.0}
fluid: {rho0: 1.0, c0: 20 * A0 * L}
domain: {lo: [-L, -L], hi: [L, L]}
geometry:
  fluid:
    - {lo: [-L / 2, -L / 2], hi: [L / 2, L / 2]}
initial: {type: extensional, U: A0}
viscosity: {model: monaghan_gingold, nu: nu}
probes: {extensional: true}
time: {end: 0.02}
output:
  frame_interval: 0.01
  color_by: speed
  color_range: [0.0, A0 * L]
