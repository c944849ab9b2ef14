extends: stress_taylor_green_re1000.yaml
name: stress_taylor_green_re10000
description: >
  Hard case: Taylor-Green at Re = 10000 to t = 5, with and without shifting.
params: {Re: 10000}
