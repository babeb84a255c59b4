# swarm-mocap on the base station: one VRPN tracker per rigid body (Motive / VICON Tracker),
# fields in mocap/include/swarm/mocap/config.hpp.
trackers:
  - {address: "Robot1@192.168.1.5:3883", bodies: [{sensor: 0, robot: 1}]}
  - {address: "Robot2@192.168.1.5:3883", bodies: [{sensor: 0, robot: 2}]}
  - {address: "Robot3@192.168.1.5:3883", bodies: [{sensor: 0, robot: 3}]}
  - {address: "Robot4@192.168.1.5:3883", bodies: [{sensor: 0, robot: 4}]}
frame: {x_axis: x, y_axis: -z, yaw: y}   # Motive's default Y-up frame
stale_after: 0.05
rate: 100
