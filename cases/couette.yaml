name: couette
description: >
  Start-up of plane Couette flow (Morris, Fox & Zhu 1997): plates at y = 0 and L, periodic in x, fluid at rest
  dragged by the upper plate moving at U0 = 1.25e-5 m/s; Re = U0 L / nu = 0.0125. Error of the row-averaged
  velocity against the series solution, in channel.csv and metrics.json.
params:
  L: 1.0e-3
  ny: 40          # particles across the channel
  nx: 16          # particles along the (periodic) channel
  nu: 1.0e-6
  U0: 1.25e-5
  layers: 4       # wall rows: the kernel support (2 h = 4 dx)
dim: 2
dx: L / ny
kernel: {type: wendland_c2, h_over_dx: 2.0}
fluid: {rho0: 1000.0, c0: 0.01}
domain: {lo: [0.0, -layers * L / ny], hi: [nx * L / ny, L + layers * L / ny], periodic: [true, false]}
geometry:
  fluid:
    - {lo: [0.0, 0.0], hi: [nx * L / ny, L]}
  walls:
    - {lo: [0.0, -layers * L / ny], hi: [nx * L / ny, 0.0]}
    - {lo: [0.0, L], hi: [nx * L / ny, L + layers * L / ny], velocity: [U0, 0.0]}
# the fluid's profile continued into the plates by a least-squares parabola (slip/no_slip_extrapolated.py): the
# Adami dummy velocity 2 v_w - v_f~ adds wall drag that the continuum limit has not (Poiseuille at ny = 40, MG at
# h = 3.5 dx: 1.18 % against 0.49 %)
walls: {slip: no_slip_extrapolated}
viscosity: {model: morris, nu: nu}
reference: {U: U0, L: L}
probes: {channel: {flow: couette, L: L}}
time: {end: 1.0}
output:
  diagnostics_every: 100
  snapshot_interval: 0.25
  frame_interval: 0.05
  color_by: speed
  color_range: [0.0, U0]
