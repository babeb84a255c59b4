# The motivating example's start (section III) under the bounded controller (6): robot 1 held at
# (0.5, 0.5), robots 2-5 sent to a square 0.45 m from it, outside the rho1 = 0.2 m circle that
# lambda2-max forces them into (motivating_lambda2.yaml). The goal formation has
# det M = 0.31 >= alpha_bar = 0.1, so the robots reach it.
name: motivating_bounded
model: single_integrator
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 0.0,
             alpha: 0.0, alpha_bar: 0.1, rho1: 0.2, rho2: 0.7, R: 0.1, r: 0.05}
limits: {v_max: 0.3}
rate: 100
duration: 30
robots:
  - {id: 1, start: [0.5, 0.5, 0.0], motion: {v: 0.0, omega: 0.0}}
  - {id: 2, start: [1.01683, 0.68811, 0.0], goal: [0.81820, 0.81820]}
  - {id: 3, start: [0.31189, 1.01683, 0.0], goal: [0.18180, 0.81820]}
  - {id: 4, start: [-0.01683, 0.31189, 0.0], goal: [0.18180, 0.18180]}
  - {id: 5, start: [0.68811, -0.01683, 0.0], goal: [0.81820, 0.18180]}
