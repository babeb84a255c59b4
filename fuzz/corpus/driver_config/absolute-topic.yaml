kind: ros2_cmd_vel
command_timeout: 2
pose_timeout: 0.01
ros2_cmd_vel: {namespace: /, topic: /lab/tb4/cmd_vel}
