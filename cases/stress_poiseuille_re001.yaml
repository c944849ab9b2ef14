extends: poiseuille.yaml
name: stress_poiseuille_re001
description: >
  Hard case: viscosity-dominated Poiseuille (Re = u_max L / nu = 0.01, the viscous time-step limit in charge),
  run at the largest dt the criteria allow and at 2x and 4x it (--set time.viscous_factor=0.25 / 0.5): it must
  either stay within the profile error bar or be stopped by the blow-up detection.
params: {F: 0.8e-4}
