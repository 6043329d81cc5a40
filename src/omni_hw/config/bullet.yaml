# The Bullet fake hardware (private parameters of the control loop with hardware: bullet).
floor: carpet               # carpet | hard (see omni_physics.cpp for the friction model)
ground_truth_rate: 500.0    # Hz on /sim/ground_truth
physics:
  step: 0.001               # s (1 kHz)
  suspension_stiffness: 20000.0  # N/m per wheel
  suspension_damping: 180.0      # N s/m per wheel
  contact_iterations: 8
