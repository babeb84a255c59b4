# Experiment 2 (the square of side 1.5 m, scenarios/experiment2.yaml, reached by t = 20 s), then
# at t = 25 s a new formation: a square of side 1.7 m about the same centre. Its sides are well
# past rho1, so its D (0.09) is below experiment 2's alpha_bar = 1 and the connectivity term would
# hold the robots short of it; the same update lowers alpha_bar to 0.05, under the new square's
# D, so Remark 1 lets them reach it exactly, while D stays above alpha = 0 throughout (README,
# "Changing goals and gains while running").
name: experiment2_reform
model: unicycle
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 1.0, ktheta: 5.0, kp: 1.0,
             alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 1.0, r: 0.45}
limits: {v_max: 0.5, omega_max: 3.9}
rate: 100
integration_step: 0.001
duration: 50
robots:
  - {id: 1, start: [-1.0, -0.8, 0.6], goal: [0.75, 0.75]}
  - {id: 2, start: [0.9, -0.95, 2.4], goal: [-0.75, 0.75]}
  - {id: 3, start: [0.95, 1.0, -2.3], goal: [-0.75, -0.75]}
  - {id: 4, start: [-0.85, 0.9, -0.9], goal: [0.75, -0.75]}
schedule:
  - time: 25
    formation: {kind: square, side: 1.7}
    gains: {alpha_bar: 0.05}
