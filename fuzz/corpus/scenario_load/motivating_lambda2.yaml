# The motivating example of section III (Fig. 2): five single integrators, rho1 = 0.20 m,
# rho2 = 0.70 m, robot 1 held at (0.5, 0.5), the others under the lambda2-maximizing law
# tau_k = kc tr(M^-1 dM/dx_k). Every robot is forced inside the rho1 circle around robot 1.
# Compare motivating_bounded.yaml: the same start under the bounded controller.
# kc = 0.05 and v_max = 0.3 m/s keep the 100 Hz steps small (the log det gradient is large when
# weights are small). Avoidance is off (ka = 0); R and r are required but unused.
name: motivating_lambda2
model: single_integrator
controller: lambda2_max
parameters: {kc: 0.05, kf: 0.0, ka: 0.0,
             alpha: 0.0, alpha_bar: 0.1, rho1: 0.2, rho2: 0.7, R: 0.1, r: 0.05}
limits: {v_max: 0.3}
rate: 100
duration: 30
robots:
  - {id: 1, start: [0.5, 0.5, 0.0], motion: {v: 0.0, omega: 0.0}}
  - {id: 2, start: [1.01683, 0.68811, 0.0]}
  - {id: 3, start: [0.31189, 1.01683, 0.0]}
  - {id: 4, start: [-0.01683, 0.31189, 0.0]}
  - {id: 5, start: [0.68811, -0.01683, 0.0]}
