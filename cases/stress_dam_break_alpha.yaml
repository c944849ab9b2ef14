extends: dam_break.yaml
name: stress_dam_break_alpha
description: >
  Hard case: the dam break run through the impact on the far wall, the run-up, the plunging back-wave and
  re-entry, to t sqrt(g/a) = 8, with artificial viscosity alpha = 0.01. The walls are 6a (three column heights)
  high: the run-up jet overtops the 3a walls of dam_break.yaml.
viscosity: {model: artificial, alpha: 0.01}
geometry: {tank: {hi: [4 * a, 6 * a]}}
time: {end: 8 / sqrt(9.81 / a)}
output: {frame_interval: 0.02, snapshot_interval: 0.25}
# lone splash droplets reach |rho - rho0| = 0.2 rho0 (continuity with few neighbours): not a blow-up
stop_if: {density_deviation: 0.3}
