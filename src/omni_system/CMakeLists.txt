cmake_minimum_required(VERSION 3.0.2)
project(omni_system)

# System-level package: no C++. It holds the launch files of the whole system, the
# seed-experiment monitor (`make demo`) and the integration rostests of the whole simulated
# system; all need every other package, so they live above them rather than inside omni_control.
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/seed_demo.py scripts/check_goal.py
  scripts/demo_paths.py scripts/obstacle_demo.py scripts/unknown_floor_cost.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The system's launch files (the repository's launch/ links to them).
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/seed_run.test)
  add_rostest(test/camera_loss.test)
  add_rostest(test/camera_loss.test ARGS path:=true)
  add_rostest(test/bad_inputs.test)
  add_rostest(test/stale_goal.test)
  add_rostest(test/sim_obstacles.test)
  # The obstacle map against the truth: five seeded layouts (make test-obstacles runs 24), the
  # launch's obstacles, and the robot driving the seed run.
  add_rostest(test/obstacle_map.test ARGS case:=layouts seeds:=0-4)
  add_rostest(test/obstacle_map.test ARGS case:=launch)
  add_rostest(test/obstacle_map.test ARGS case:=drive)
  # Navigation round the mapped obstacles: refusals, a walking cylinder, a dropped box, a stale map.
  add_rostest(test/navigation.test)
  # Three seeded random layouts against the truth (make nav-eval runs 50).
  add_rostest(test/nav_eval.test ARGS seeds:=0-2)
  add_rostest(test/diagnostics_agg.test)
  # A lockstep client's process killed: simulated time goes on at once.
  add_rostest(test/lockstep_client_killed.test)
  # A clean shutdown closes the node's links only once roscpp has taken the request (it looks
  # every 0.1 s) and unregistered; on a loaded machine that took 0.3 s. sync_timeout is 2 s.
  add_rostest(test/lockstep_client_killed.test ARGS kill:=rosnode max_stall:=0.5)
  # The simulated base in lockstep (omni_system.sim_client): the manual patterns against the
  # ideal motion, the hard floor, the same run at any sim_speed, the follower's straight run,
  # the fusion with and without the camera.
  add_rostest(test/sim_manual_patterns.test)
  add_rostest(test/sim_hard_floor.test)
  add_rostest(test/wheel_check_on_blocks.test)
  # The wheel check under the camera: a clean robot, then a mirrored unit and two swapped cables.
  add_rostest(test/wheel_check_camera.test)
  add_rostest(test/wheel_check_cunet.test)
  add_rostest(test/sim_speed_equivalence.test)
  add_rostest(test/follower_straight_run.test)
  # The follower's goal outcomes (move_base action) and its stop on a hardware fault, on the
  # simulated base with the ground truth as its pose.
  add_rostest(test/follower_actions.test)
  add_rostest(test/follow_path.test)
  add_rostest(test/follower_hardware_fault.test)
  add_rostest(test/pose_fusion.test)
  add_rostest(test/pose_fusion_no_camera.test)
  # The tracker's accuracy over the workspace on simulated frames: clean at both sizes, and
  # hard frames (light 0.6x and 1.3x, pixel noise 4, one-pixel blur, distractor balls) at 320x240.
  # The silhouette fit measured 0.83-0.88 mm and 0.15-0.26 deg at lights 0.6, 1.0 and 1.3; the
  # bars are the tracker's targets, 1 mm and 0.3 deg. On the blurred hard frames it keeps the
  # weighted centroid (run either with centroid_method:=saturation_weighted to compare).
  add_rostest(test/vision_accuracy.test ARGS label:=clean_320 max_rms_mm:=1.0 max_yaw_rms_deg:=0.3)
  add_rostest(test/vision_accuracy.test ARGS label:=clean_dim light:=0.6 max_rms_mm:=1.0 max_yaw_rms_deg:=0.3)
  add_rostest(test/vision_accuracy.test ARGS label:=clean_bright light:=1.3 max_rms_mm:=1.0 max_yaw_rms_deg:=0.3)
  add_rostest(test/vision_accuracy.test ARGS label:=clean_640 size:=640 max_rms_mm:=1.0 max_error_mm:=3.0 max_yaw_rms_deg:=0.5)
  # On hard frames a marker seen right in front of a distractor is measured with part of it:
  # the worst single frame is allowed 15 mm (a pair of the wrong balls would be 100 mm off).
  add_rostest(test/vision_accuracy.test ARGS label:=hard_dim light:=0.6 noise:=4.0 blur:=1.0
    distractors:=true max_rms_mm:=3.0 max_error_mm:=15.0 max_yaw_rms_deg:=1.5)
  add_rostest(test/vision_accuracy.test ARGS label:=hard_bright light:=1.3 noise:=4.0 blur:=1.0
    distractors:=true max_rms_mm:=3.0 max_error_mm:=15.0 max_yaw_rms_deg:=1.5)
  # calibrate_colours: shifted colours the defaults miss, calibrated back; a second pair refused.
  add_rostest(test/calibrate_colours.test ARGS case:=shifted)
  add_rostest(test/calibrate_colours.test ARGS case:=ambiguous)
  # The simulated camera nodelet in lockstep with the simulator.
  add_rostest(test/sim_camera.test)
  add_rostest(test/sim_camera.test ARGS case:=late latency:=0.1)
  add_rostest(test/sim_camera.test ARGS case:=clock_ahead camera_clock_offset:=0.02)
  # robot.launch vision:=false against driver_sim.launch (cunet_harness).
  add_rostest(test/cunet_robot.test)
  add_rostest(test/cunet_robot.test ARGS mode:=lossy drop_fraction:=0.1)
  # Stalled clock, simulated time refused, one deaf driver, replayed frames, shutdown.
  add_rostest(test/cunet_safety.test)
  # The paper's two-PC split (two roslaunch processes, ROS_IP 127.0.0.1 / 127.0.0.2): the camera
  # PC's clock in step, 20 ms ahead (accepted, costs speed x offset), 0.2 s ahead (refused).
  add_rostest(test/two_pc_split.test)
  add_rostest(test/two_pc_split.test ARGS case:=ahead_20ms camera_clock_offset:=0.02)
  add_rostest(test/two_pc_split.test ARGS case:=ahead_200ms camera_clock_offset:=0.2)
  # rviz end to end: the whole simulated system, rviz on a virtual display the test starts,
  # a "2D Nav Goal" click at a computed pixel; the robot must drive to the clicked point.
  add_rostest(test/rviz_click_goal.test)
  # Issue 17's table of paths through the camera (path_table.test, one row a run): two rows
  # here, a curve and stopped corners; `make test-paths` (tools/test_paths.sh) runs them all.
  add_rostest(test/path_table.test ARGS pattern:=circle)
  add_rostest(test/path_table.test ARGS pattern:=square)
  # The verify mode of calibrate_extrinsics: a right camera passes, one tilted 1 deg more is caught.
  add_rostest(test/extrinsics_check.test ARGS tilt_offset_deg:=0.0)
  add_rostest(test/extrinsics_check.test ARGS tilt_offset_deg:=1.0)
  # calibrate_kinematics on a simulated robot with other wheels than the URDF's (about 30 s);
  # `make test-kinematics` (tools/test_kinematics.sh) adds another robot.
  add_rostest(test/kinematic_calibration.test)
  # tools/check_package_graph.py (make lint) on the real package.xml files and on copies that
  # break the layering. A plain unittest, no master: JUnit through rosunit.
  catkin_run_tests_target(pyunit test_package_graph pyunit-test_package_graph.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_package_graph.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_package_graph.xml")
  # The path analysis (omni_system.path_record) on made-up runs of known error; no master.
  catkin_run_tests_target(pyunit test_path_analysis pyunit-test_path_analysis.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_path_analysis.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_path_analysis.xml")
  # The obstacle map's judge (omni_system.obstacle_eval) on made-up maps of known error; no master.
  catkin_run_tests_target(pyunit test_obstacle_eval pyunit-test_obstacle_eval.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_obstacle_eval.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_obstacle_eval.xml")
endif()
