extends: stress_dam_break_alpha.yaml
name: stress_dam_break_mg
description: >
  Hard case: the long dam break (to t sqrt(g/a) = 8) with Monaghan-Gingold at the physical viscosity of water.
viscosity: {model: monaghan_gingold, nu: 1.0e-6}
