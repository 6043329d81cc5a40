# The Bullet fake hardware (private parameters of the control loop with hardware: bullet).
floor: carpet               # carpet | hard (see omni_physics.cpp for the friction model)
# Hz of /clock and of /sim/ground_truth; both also go out at every cycle a lockstep client
# (the sim camera, the follower) waits at. At 500 Hz (every cycle) /clock to a dozen nodes
# was most of the simulation's cost. Tests that judge a run on ground truth take 500.
clock_rate: 100.0
ground_truth_rate: 100.0
# /joint_states (the wheels' tf, for display) at 10 Hz of simulated time: Debian's
# robot_state_publisher asks the master for tf_prefix on every message, which at many times
# real time cost it and the master 14 % of the CPU.
joint_states_rate: 10.0
physics:
  step: 0.001               # s (1 kHz)
  suspension_stiffness: 20000.0  # N/m per wheel
  suspension_damping: 180.0      # N s/m per wheel
  contact_iterations: 8
