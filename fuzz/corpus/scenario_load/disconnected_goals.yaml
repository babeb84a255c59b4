# Remark 2: goals that form a disconnected network (corners of a 10 m square, far beyond
# rho2 = 2.3 m). Formation errors are finite while the connectivity barrier is not, so the
# network must stay connected (lambda2 > 0) at every tick; the robots stop where the two
# balance instead of reaching their goals. Speeds are clipped to v_max per robot: at 100 Hz an
# unclipped first step towards such far goals would jump the barrier.
name: disconnected_goals
model: single_integrator
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 0.1,
             alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}
limits: {v_max: 0.5}
rate: 100
duration: 30
robots:
  - {id: 1, start: [-0.6, -0.6, 0.0], goal: [-5.0, -5.0]}
  - {id: 2, start: [0.6, -0.6, 0.0], goal: [5.0, -5.0]}
  - {id: 3, start: [0.6, 0.6, 0.0], goal: [5.0, 5.0]}
  - {id: 4, start: [-0.6, 0.6, 0.0], goal: [-5.0, 5.0]}
