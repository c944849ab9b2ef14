name: dam_break_3d
description: >
  Small 3-D dam break (proves the 3-D path): a column a x 2a x a collapses in a tank 4a x 3a x a.
params:
  a: 0.146
  a_over_dx: 10
dim: 3
dx: a / a_over_dx
kernel: {type: wendland_c2, h_over_dx: 1.5}
fluid: {rho0: 1000.0, c0: 25.0}
gravity: [0.0, -9.81, 0.0]
geometry:
  fluid:
    - {lo: [0.0, 0.0, 0.0], hi: [a, 2 * a, a]}
  tank: {lo: [0.0, 0.0, 0.0], hi: [4 * a, 3 * a, a]}
initial: {type: hydrostatic}
walls: {slip: no_slip, repulsion: 0.05}   # repulsion: thin films and jets at p ~ 0 stay off the walls
density_diffusion: {type: antuono, delta: 0.1}
viscosity: {model: artificial, alpha: 0.02}
reference: {U: sqrt(2 * 9.81 * 2 * a), L: a}
probes: {front: {a: a}}
time: {end: 0.3}
output:
  frame_interval: 0.02
  snapshot_interval: 0.1
  color_by: speed
  color_range: [0.0, 3.0]
