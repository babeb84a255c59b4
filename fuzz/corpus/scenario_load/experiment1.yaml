# Experiment 1 of the paper (Fig. 4): robot 4 drives a circle (v = 0.3 m/s, omega = 0.25 rad/s,
# radius 1.2 m about the origin) while robots 1-3 run controller (8) with kf = 0: they move only
# to keep det M >= alpha_bar = 20 and to avoid collisions. The start is connected but weakly
# (det M = 0.006), so the connectivity term acts from the first tick.
# Table I, Exp 1. kp is not in the table: kp = 1 makes the unicycle's speed equal the
# single-integrator controller's speed when aligned. Limits: iRobot Create (0.5 m/s wheel speed,
# 0.258 m wheelbase -> 3.9 rad/s).
name: experiment1
model: unicycle
controller: bounded
parameters: {kc: 1.0, kf: 0.0, ka: 0.1, ktheta: 5.0, kp: 1.0,
             alpha: 0.0, alpha_bar: 20.0, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}
limits: {v_max: 0.5, omega_max: 3.9}
rate: 100
integration_step: 0.001
duration: 60
robots:
  - {id: 1, start: [-1.2, 0.6, 0.0]}
  - {id: 2, start: [0.2, 1.4, 0.0]}
  - {id: 3, start: [1.3, 0.2, 0.0]}
  - {id: 4, start: [0.0, -1.2, 0.0], motion: {v: 0.3, omega: 0.25}}
