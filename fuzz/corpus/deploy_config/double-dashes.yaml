name: my--lab
scenario: experiment2.yaml
domain: 0
lease: 1.0
spdp_interval: 0.5
bin_dir: /usr/local/bin
install_dir: /opt/swarm
start_wait: 120
hosts:
  - name: base--1
    address: 192.168.1.10
    interface: wl--an0
    run:
      - {process: mocap, config: mocap.yaml}
      - {process: coordinator}
      - {process: coordinator, strength: 50}
      - {process: recorder, out: run}
  - name: robot1
    address: 192.168.1.11
    interface: wl--an0
    xmit_loss_permille: 20
    run:
      - {process: agent, id: 1, args: [--log-level, debug]}
      - {process: driver, id: 1, config: create2.yaml}
  - {name: robot2, address: 192.168.1.12, interface: wlan0, run: [{process: agent, id: 2}]}
  - {name: robot3, address: 192.168.1.13, interface: wlan0, run: [{process: agent, id: 3}]}
  - name: robot4
    address: 192.168.1.14
    interface: wl--an0
    run: [{process: agent, id: 4}, {process: driver, id: 4, config: create3.yaml}]
