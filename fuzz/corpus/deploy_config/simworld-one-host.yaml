name: lo
scenario: experiment2.yaml
bin_dir: "/opt/my swarm/bin"
install_dir: "/srv/100% swarm"
hosts:
  - name: laptop
    address: 127.0.0.1
    interface: lo
    run:
      - {process: simworld}
      - {process: coordinator}
      - {process: recorder, out: "/var/log/swarm run"}
      - {process: agent, id: 1, args: ["$(id)", "a'b", ";"]}
      - {process: agent, id: 2}
      - {process: agent, id: 3}
      - {process: agent, id: 4}
