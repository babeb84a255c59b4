kind: create_oi
create_oi: {port: /dev/ttyS1, baud: 57600, mode: full, wheelbase: 0.258}
