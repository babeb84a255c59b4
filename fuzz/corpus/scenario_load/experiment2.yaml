# Experiment 2 of the paper (Fig. 5): four Creates converge to a square formation with controller
# (8) while keeping connectivity and avoiding collisions. Each robot starts near the corner
# opposite its goal, so formation control alone would send all four through the goals' centroid.
# The start is weakly connected (det M = 0.0015); the goal square (side 1.5 m) has
# det M = 2.0 >= alpha_bar = 1, so Remark 1 says the robots reach it exactly. Starts are slightly
# asymmetric: a perfectly symmetric start is a saddle where avoidance cancels formation control.
# Table I, Exp 2. kp = 1 (not in the table); limits of an iRobot Create.
name: experiment2
model: unicycle
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 1.0, ktheta: 5.0, kp: 1.0,
             alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 1.0, r: 0.45}
limits: {v_max: 0.5, omega_max: 3.9}
rate: 100
integration_step: 0.001
duration: 40
robots:
  - {id: 1, start: [-1.0, -0.8, 0.6], goal: [0.75, 0.75]}
  - {id: 2, start: [0.9, -0.95, 2.4], goal: [-0.75, 0.75]}
  - {id: 3, start: [0.95, 1.0, -2.3], goal: [-0.75, -0.75]}
  - {id: 4, start: [-0.85, 0.9, -0.9], goal: [0.75, -0.75]}
