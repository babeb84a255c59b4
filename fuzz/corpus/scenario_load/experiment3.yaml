# Experiment 3 (Table I, Exp 3: kf = 0, ka = 0.1, alpha_bar = 2): the connectivity controller
# alone (with avoidance). Four robots start spread out and barely connected (det M = 7e-4); they
# move only until det M reaches alpha_bar = 2 and then stop: connectivity is restored to the
# threshold, not maximized (Prop. IV.1), and alpha_bar tunes where they stop (compare
# experiment 1, alpha_bar = 20). The paper does not describe this run; this is our reading.
name: experiment3
model: unicycle
controller: bounded
parameters: {kc: 1.0, kf: 0.0, ka: 0.1, ktheta: 5.0, kp: 1.0,
             alpha: 0.0, alpha_bar: 2.0, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}
limits: {v_max: 0.5, omega_max: 3.9}
rate: 100
integration_step: 0.001
duration: 20
robots:
  - {id: 1, start: [-1.4, 0.2, 0.0]}
  - {id: 2, start: [0.1, 1.3, 1.0]}
  - {id: 3, start: [1.3, 0.0, 2.0]}
  - {id: 4, start: [0.1, -1.4, -1.0]}
