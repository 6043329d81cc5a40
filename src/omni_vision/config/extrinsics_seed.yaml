# Camera extrinsics of the seed experiment. Write your own with
# calibrate_extrinsics and pass it to vision.launch / robot.launch.
camera_height: 1.83      # m, focal point above the floor
camera_tilt_deg: 45.47   # optical axis from the downward vertical (0 looks straight down)
