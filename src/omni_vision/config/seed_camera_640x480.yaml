# The seed camera at 640×480: the same field of view as seed_camera.yaml (fx = fy = 686),
# no distortion.
image_width: 640
image_height: 480
camera_name: seed_camera_640x480
camera_matrix:
  rows: 3
  cols: 3
  data: [686.0, 0.0, 320.0, 0.0, 686.0, 240.0, 0.0, 0.0, 1.0]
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
  data: [686.0, 0.0, 320.0, 0.0, 0.0, 686.0, 240.0, 0.0, 0.0, 0.0, 1.0, 0.0]
