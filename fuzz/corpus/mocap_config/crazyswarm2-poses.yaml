ros2:
  domain: 30
  message: motion_capture_tracking_interfaces/msg/NamedPoseArray
  bodies: [{name: cf1, robot: 1}, {name: cf231, robot: 2}]
handshake_timeout: 60
