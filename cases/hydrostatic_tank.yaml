name: hydrostatic_tank
description: >
  Water at rest in a tank: the pressure must stay hydrostatic (p = rho0 g (H - y)) and the fluid at rest.
params:
  H: 0.2            # water depth (m)
  H_over_dx: 20
  g: 9.81
dim: 2
dx: H / H_over_dx
kernel: {type: wendland_c2, h_over_dx: 2.0}
fluid: {rho0: 1000.0, c0: 10 * sqrt(g * H)}
gravity: [0.0, -g]
geometry:
  fluid:
    - {lo: [0.0, 0.0], hi: [2 * H, H]}
  tank: {lo: [0.0, 0.0], hi: [2 * H, H]}   # walls end at the water level: wall particles above a free
                                           # surface disturb the contact corner (max |v| ~2% sqrt(gH))
initial: {type: hydrostatic}
walls: {slip: no_slip}
density_diffusion: {type: antuono, delta: 0.1}
viscosity: {model: artificial, alpha: 0.02}
reference: {U: sqrt(g * H), L: H}
time: {end: 2.0}
output:
  frame_interval: 0.1
  snapshot_interval: 0.5
  diagnostics_every: 50
  color_by: pressure
  color_range: [0.0, 1000 * g * H]
