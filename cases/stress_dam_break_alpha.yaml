extends: dam_break.yaml
name: stress_dam_break_alpha
description: >
  Hard case: the dam break run through the impact on the far wall, the run-up, the plunging back-wave and
  re-entry, to t sqrt(g/a) = 8, with artificial viscosity alpha = 0.01.
viscosity: {model: artificial, alpha: 0.01}
time: {end: 8 / sqrt(9.81 / a)}
output: {frame_interval: 0.02, snapshot_interval: 0.25}
