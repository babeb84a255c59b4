# Remark 2 with goals off the start's centre: the corners of a 10 m square centred at (2, 1),
# far beyond rho2 = 2.3 m, so the robots stop where formation and connectivity balance. With the
# default per-robot clipping at 100 Hz the swarm ends in a saturated limit cycle and its centroid
# misses the goals' centroid (Prop. IV.3 fails on every clipped tick); `saturation: common` keeps
# the per-tick centroid law, and `guard: {descent: true}` removes the limit cycle
# (docs/controllers.md, "Saturation and the guard").
name: remark2_offset
model: single_integrator
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 0.1,
             alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}
limits: {v_max: 0.5}
rate: 100
duration: 60
robots:
  - {id: 1, start: [-0.6, -0.6, 0.0], goal: [-3.0, -4.0]}
  - {id: 2, start: [0.6, -0.6, 0.0], goal: [7.0, -4.0]}
  - {id: 3, start: [0.6, 0.6, 0.0], goal: [7.0, 6.0]}
  - {id: 4, start: [-0.6, 0.6, 0.0], goal: [-3.0, 6.0]}
