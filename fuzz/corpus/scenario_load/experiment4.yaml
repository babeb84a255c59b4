# Experiment 4 (Table I, Exp 4: kf = 1, ka = 0.1, alpha_bar = 1, R = 0.7, r = 0.4): from a
# tight square (complete graph, det M = 43) to a line 1.4 m apart, in an order that makes the
# paths cross. The line's end-to-end pairs are 2.8 and 4.2 m apart, beyond rho2 = 2.3 m: three
# edges must break, which an edge-preserving controller forbids. The square is slightly
# irregular so that no mirror symmetry makes two robots meet head-on at a saddle. The line has det M = 1.2 >=
# alpha_bar, so the robots reach it. The paper does not describe this run; this is our reading.
name: experiment4
model: unicycle
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 0.1, ktheta: 5.0, kp: 1.0,
             alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}
limits: {v_max: 0.5, omega_max: 3.9}
rate: 100
integration_step: 0.001
duration: 40
robots:
  - {id: 1, start: [-0.55, -0.45, 0.0], goal: [0.7, 0.0]}
  - {id: 2, start: [0.5, -0.5, 3.1], goal: [-0.7, 0.0]}
  - {id: 3, start: [0.5, 0.55, 2.0], goal: [-2.1, 0.0]}
  - {id: 4, start: [-0.5, 0.5, -1.0], goal: [2.1, 0.0]}
