# The motor bus on CUnet (doc/cunet.md has the memory map). Loaded by the hardware
# interface (control_loop, hardware: cunet) and by the driver simulator alike.
cunet:
  transport: udp            # udp (loopback by default) | shm (one host) | board (a CUnet board driver)
  lost_after_cycles: 25     # a station is lost after this many silent cycles of the reader (50 ms at 500 Hz,
                            # as the heartbeat timeout: a loaded PC can miss a 20 ms window)
  heartbeat_timeout: 0.05   # s, at most 0.5: the driver stops its motor, the PC declares a driver lost
  key_file: ~/.ros/omni_cunet.key  # 32 random bytes, mode 0600, owned by the user: rosrun omni_hw cunet_keygen FILE
  pc: {address: 1, first_block: 0}   # blocks 0..3 command of joint i (first_block + i), 4..7 auth trailer
  udp:
    bind_address: 127.0.0.1 # anything but loopback (127.0.0.0/8, ::1) also needs allow_network: true
    allow_network: false
    pc_port: 47100
    drivers_port: 47101
    pc_host: 127.0.0.1      # where the drivers send
    drivers_host: 127.0.0.1 # where the PC sends
  shm: {name: /omni_cunet}
  joints: [wheel_0_joint, wheel_1_joint, wheel_2_joint, wheel_3_joint]
  drivers:                  # six blocks each (two of status, four of auth trailer); counts are of the
                            # motor shaft, behind the 1:5 belt
    wheel_0_joint: {address: 2, first_block: 8,  encoder_cpr: 4096, pulley_ratio: 5.0, direction: 1}
    wheel_1_joint: {address: 3, first_block: 14, encoder_cpr: 4096, pulley_ratio: 5.0, direction: 1}
    wheel_2_joint: {address: 4, first_block: 20, encoder_cpr: 4096, pulley_ratio: 5.0, direction: 1}
    wheel_3_joint: {address: 5, first_block: 26, encoder_cpr: 4096, pulley_ratio: 5.0, direction: 1}
