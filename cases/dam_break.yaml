name: dam_break
description: >
  2-D dam break: a water column of width a and height 2a collapses in a tank 4a long (Martin & Moyce 1952,
  n^2 = 2; Koshizuka & Oka 1996 with a = 0.146 m). Front position Z = x/a against T = t sqrt(2 g / a) in front.csv.
params:
  a: 0.146           # column width (m)
  a_over_dx: 50      # resolution (the default run takes about a minute on 2 cores)
dim: 2
dx: a / a_over_dx
kernel: {type: wendland_c2, h_over_dx: 2.0}
fluid: {rho0: 1000.0, c0: 25.0}
gravity: [0.0, -9.81]
geometry:
  fluid:
    - {lo: [0.0, 0.0], hi: [a, 2 * a]}
  # walls 4a high: the run-up on the far wall reaches 3.5a by t = 0.5 (over walls 3a high its tip left the tank in
  # some runs)
  tank: {lo: [0.0, 0.0], hi: [4 * a, 4 * a]}
initial: {type: hydrostatic}
walls: {slip: no_slip, repulsion: 0.05}   # repulsion: thin films and jets at p ~ 0 stay off the walls
density_diffusion: {type: antuono, delta: 0.1}
viscosity: {model: artificial, alpha: 0.02}
reference: {U: sqrt(2 * 9.81 * 2 * a), L: a}
probes: {front: {a: a}}
time: {end: 0.5}
output:
  frame_interval: 0.01
  snapshot_interval: 0.1
  color_by: speed
  color_range: [0.0, 3.0]
