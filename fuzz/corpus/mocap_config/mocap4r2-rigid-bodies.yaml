trackers:
  - address: "Tracker0@127.0.0.1:3883"
    bodies: [{sensor: 0, robot: 1}]
ros2:
  message: mocap4r2_msgs/msg/RigidBodies
  topic: /lab/rigid_bodies
  bodies: [{name: robot2, robot: 2}, {name: '3', robot: 3}]
handshake_timeout: 0.1
