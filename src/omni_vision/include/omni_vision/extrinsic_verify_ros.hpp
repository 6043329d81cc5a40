// `calibrate_extrinsics --verify`: the extrinsics checked on the running system (ROS layer).
// The robot drives a square through /omni_control/follow_path under the camera; its track on
// /omni_vision/pose is compared with /odom's by checkTiltAgainstOdometry (extrinsic_check.hpp).
#pragma once

namespace omni_vision {

// argv holds the options after --verify. Returns the exit status: 0 the tilt within tolerance,
// 1 a tilt error found (the fix printed), 2 the check could not run (the reason printed).
int runExtrinsicsVerify(int argc, char** argv);

}  // namespace omni_vision
