extends: standing_wave.yaml
name: stress_standing_wave_morris
description: >
  Hard case: free surface with Morris at low resolution (H/dx = 20): stable.
params: {H_over_dx: 20}
viscosity: {model: morris, nu: nu}
