extends: taylor_green.yaml
name: stress_taylor_green_re1000
description: >
  Hard case: Taylor-Green at Re = 1000 to t = 5 (particle clustering is the known failure); run with and without
  shifting (--set shifting.type=none).
params: {Re: 1000}
time: {end: 5.0}
