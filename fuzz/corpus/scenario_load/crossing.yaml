# Six single integrators on a circle of radius 1.2 m, each sent to the antipodal point, headings
# towards the goal for the unicycle variant: with formation control alone all six would pass the
# centre at nearly the same time. Angles are irregular (0, 62, 117, 183, 238, 301 deg): a
# perfectly symmetric start is a saddle where avoidance cancels formation control. Collision
# avoidance (7) must keep every pair farther than r = 0.45 m. The goal ring has det M >= alpha_bar.
name: crossing
model: single_integrator
controller: bounded
parameters: {kc: 1.0, kf: 1.0, ka: 1.0,
             alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 1.0, r: 0.45}
limits: {v_max: 0.5}
rate: 100
duration: 40
robots:
  - {id: 1, start: [1.20000, 0.00000, 3.14159], goal: [-1.20000, 0.00000]}
  - {id: 2, start: [0.56337, 1.05954, -2.06], goal: [-0.56337, -1.05954]}
  - {id: 3, start: [-0.54479, 1.06921, -1.1], goal: [0.54479, -1.06921]}
  - {id: 4, start: [-1.19836, -0.06280, 0.05], goal: [1.19836, 0.06280]}
  - {id: 5, start: [-0.63590, -1.01766, 1.01], goal: [0.63590, 1.01766]}
  - {id: 6, start: [0.61805, -1.02860, 2.1], goal: [-0.61805, 1.02860]}
