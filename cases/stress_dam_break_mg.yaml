extends: stress_dam_break_alpha.yaml
name: stress_dam_break_mg
description: >
  Hard case: the long dam break (to t sqrt(g/a) = 8) with Monaghan-Gingold at the physical viscosity of water.
  Nearly inviscid, the run-up jet climbs past 8a: the 6a tank has a lid.
viscosity: {model: monaghan_gingold, nu: 1.0e-6}
geometry: {tank: {open_top: false}}
