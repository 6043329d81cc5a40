# diagnostic_aggregator analyzers: /diagnostics grouped on /diagnostics_agg.
# Status names are "<node>: <task>"; nodelets in a manager report under the manager's name,
# so the camera tasks are matched on the task alone.
pub_rate: 1.0
analyzers:
  camera:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Camera
    # the tracker and the obstacle sensing (camera_manager or vision_manager), the V4L2 capture
    contains: [': marker_tracker', ': obstacle_sensor', ': Capture']
  control:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Control
    startswith: ['control_loop: control_loop', 'control_loop: base_controller', 'pose_fusion:', 'follower:',
                 'teleop:']
    contains: [': joystick']
  hardware:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Hardware
    # the hardware interface: Bullet in simulation, CUnet on the robot
    startswith: ['control_loop: hardware']
  simulation:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Simulation
    # the simulated camera and the motor-driver simulator's stations
    startswith: ['sim_camera:', 'driver_sim:']
