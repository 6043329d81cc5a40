# The simulated world at header.stamp (simulator only), in one message so that whoever draws it
# (the simulated camera) has the robot and the obstacles of the same instant.
Header header
geometry_msgs/Pose robot   # base_link in world
SimObstacle[] obstacles
