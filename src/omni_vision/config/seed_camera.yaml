# The seed camera: intrinsics of the overhead camera before calibration (about 50° of
# horizontal field of view at 320×240, no distortion). camera_info_manager / ROS
# camera_calibration_parsers format; the simulated camera renders with these.
image_width: 320
image_height: 240
camera_name: seed_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [343.0, 0.0, 160.0, 0.0, 343.0, 120.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [343.0, 0.0, 160.0, 0.0, 0.0, 343.0, 120.0, 0.0, 0.0, 0.0, 1.0, 0.0]
