trackers:
  - address: "Tracker0@127.0.0.1:3883"
    bodies: [{sensor: 0, robot: 1}, {sensor: 1, robot: 2}]
ros2:
  domain: 3
  reliability: reliable
  bodies: [{topic: /vrpn_client_node/robot3/pose, robot: 3}, {topic: robot4/pose, robot: 4}]
frame: {x_axis: -y, y_axis: x, origin: [0.5, -0.25], yaw: z, yaw_offset: 0.1}
stale_after: 1
rate: 10000
quaternion_tolerance: 1
reconnect_max: 60
