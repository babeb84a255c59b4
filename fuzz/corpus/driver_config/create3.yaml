# swarm-driver for a ROS 2 base (iRobot Create 3, TurtleBot 4): geometry_msgs/Twist on
# rt/robot4/cmd_vel over the same Cyclone DDS, no ROS installation (docs/driver.md).
kind: ros2_cmd_vel
command_timeout: 0.5
pose_timeout: 0.1
ros2_cmd_vel:
  namespace: /robot4     # the robot's ROS 2 namespace
  topic: cmd_vel
  domain: 0              # the robot's ROS_DOMAIN_ID
