# Far goals with a stiff formation gain: kf = 10 (10x Table I) and goals 70 m from the start, on
# a square of side 2 m turned by 45 degrees (its diagonals, 2.83 m, exceed rho2 = 2.3 m, so
# D(x_d) < alpha_bar and the robots stop about 0.3 m short, on the connectivity barrier). Every
# raw command is hundreds of m/s, so the whole trip is saturated. At 100 Hz per-robot clipping
# leaves the centroid off the goals' centroid and the swarm in a limit cycle; common saturation
# keeps the centroid law; the guard's descent condition lets it settle (docs/controllers.md,
# "Saturation and the guard").
name: far_goals
model: single_integrator
controller: bounded
parameters: {kc: 1.0, kf: 10.0, ka: 0.1,
             alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}
limits: {v_max: 0.5}
rate: 100
duration: 200
robots:
  - {id: 1, start: [-0.6, -0.55, 0.0], goal: [54.586, 43.0]}
  - {id: 2, start: [0.6, -0.6, 0.0], goal: [56.0, 41.586]}
  - {id: 3, start: [0.6, 0.6, 0.0], goal: [57.414, 43.0]}
  - {id: 4, start: [-0.6, 0.6, 0.0], goal: [56.0, 44.414]}
