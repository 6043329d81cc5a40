# Marker tracker (private parameters; also live through dynamic_reconfigure).
# Hue in degrees 0-360 (a min above the max wraps through 0), saturation and value 0-255.
# The balls' geometry comes from robot_description (marker_center_link, marker_heading_link).
blue_hue_min: 205.0
blue_hue_max: 250.0
blue_sat_min: 100
blue_sat_max: 255
blue_val_min: 40
blue_val_max: 255
green_hue_min: 100.0
green_hue_max: 150.0
green_sat_min: 100
green_sat_max: 255
green_val_min: 40
green_val_max: 255
min_area: 3              # px
size_tolerance: 2.5      # blob area within [1/t, t] x the ball's expected area there
min_fill: 0.45          # blob area / bounding box
pair_tolerance: 0.025    # m, error allowed on the balls' 0.12 m spacing
centroid_sigma: 0.15     # px, centroid noise for the published covariance
neighbour_hue_margin: 0.0  # deg: a ball beside something this near its hue range is not measured (0: its own hues only)
use_roi: true
# The floor footprint published on /omni_vision/footprint (latched, world): the image border
# cast onto the plane of the centre ball, this far inside the border; rays past the horizon
# stop at the range. The follower allows goals only inside it.
footprint_inset_px: 16.0
footprint_max_range: 10.0  # m
