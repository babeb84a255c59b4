# The paper's lab: four robots tracked by motion capture, a base station.
#   swarm deploy deploy/examples/lab.yaml --emit out/lab
# writes out/lab/<host>/ for every host below (launch.sh, cyclonedds.xml, systemd/, configs);
# with --secure also each host's DDS Security identities in out/lab/<host>/keys.
# Fields and checks: deploy/include/swarm/deploy/deployment.hpp.
name: lab
scenario: ../../scenarios/experiment2.yaml
domain: 1               # the swarm's; robot4's ROS 2 nodes keep theirs (0, create3.yaml): a
                        # secured swarm domain (--secure) would refuse them, unsecured as they are
lease: 1.0              # s: a robot computer that drops off is noticed within it
spdp_interval: 0.5      # s: how soon a returning one is rediscovered
bin_dir: /usr/local/bin # where `cmake --install build` put swarm-*
install_dir: /opt/swarm
hosts:
  - name: base          # the base station: tracker bridge, coordinator, recorder
    address: 192.168.1.10
    interface: wlan0
    run:
      - {process: mocap, config: mocap.yaml}
      - {process: coordinator}
      - {process: recorder, out: run}
  # Robots 1-3: iRobot Create 2 with a small computer on its serial port.
  - name: robot1
    address: 192.168.1.11
    interface: wlan0
    run:
      - {process: agent, id: 1}
      - {process: driver, id: 1, config: create2.yaml}
  - name: robot2
    address: 192.168.1.12
    interface: wlan0
    run:
      - {process: agent, id: 2}
      - {process: driver, id: 2, config: create2.yaml}
  - name: robot3
    address: 192.168.1.13
    interface: wlan0
    run:
      - {process: agent, id: 3}
      - {process: driver, id: 3, config: create2.yaml}
  # Robot 4: a TurtleBot 4 (iRobot Create 3 base driven over ROS 2 cmd_vel).
  - name: robot4
    address: 192.168.1.14
    interface: wlan0
    run:
      - {process: agent, id: 4}
      - {process: driver, id: 4, config: create3.yaml}
