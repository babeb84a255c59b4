# swarm-driver for an iRobot Create 2 on a USB serial cable (docs/driver.md).
kind: create_oi
command_timeout: 0.5     # s without a fresh command: stop
pose_timeout: 0.1        # s: only commands answering a recent valid pose are sent
create_oi:
  port: /dev/ttyUSB0     # the user needs the dialout group
  baud: 115200           # Create 2 (Create 1: 57600)
  mode: safe             # the robot's own cliff/wheel-drop reflexes stay on
  wheelbase: 0.235       # m (Create 1: 0.258)
  max_wheel_speed: 0.5   # m/s, the OI's limit
