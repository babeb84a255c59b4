name: sims
scenario: experiment2.yaml
hosts:
  - name: base
    address: 127.0.0.1
    interface: lo
    run:
      - {process: simworld}
      - {process: coordinator}
      - {process: agent, id: 1-2}
      - {process: agent, id: "3,4"}
