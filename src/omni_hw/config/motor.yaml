# The motor and driver model, shared by the Bullet fake hardware and the CUnet driver
# simulator (same component, same values). Geared DC motor behind the 1:5 pulley.
motor:
  supply_voltage: 12.0      # V
  resistance: 2.0           # ohm
  back_emf: 0.1             # V s/rad at the motor output: 120 rad/s no-load, 24 rad/s at the wheel
  torque_constant: 0.1      # N m/A
  current_limit: 3.0        # A (driver limit): 1.5 N m at the wheel
  rotor_inertia: 2.0e-05    # kg m^2 at the motor output
  viscous_friction: 0.0001  # N m s/rad at the motor output
  pulley_ratio: 5.0         # motor turns per wheel turn
driver:
  rate: 1000.0              # Hz, PI velocity loop
  kp: 2.0                   # V per rad/s
  ki: 40.0                  # V per rad
  encoder_cpr: 4096.0       # counts per motor revolution
  speed_filter: 0.005       # s
  bench_current_limit: 0.3  # A while a lifted wheel is tested alone (0.15 N m at the wheel): a wheel whose
                            # loop runs away gains under 200 rad/s^2 on blocks, and is stopped below 3 rad/s
