cmake_minimum_required(VERSION 3.0.2)
project(omni_control)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  actionlib actionlib_msgs diagnostic_msgs diagnostic_updater dynamic_reconfigure geometry_msgs
  move_base_msgs nav_msgs nodelet omni_description omni_hw omni_msgs pluginlib roscpp rosgraph_msgs
  sensor_msgs std_srvs tf2 tf2_geometry_msgs tf2_ros visualization_msgs)
find_package(Eigen3 REQUIRED)

# The Python module (the patterns, the pattern tool's client); before the dynamic_reconfigure
# module, which shares its name.
catkin_python_setup()
generate_dynamic_reconfigure_options(cfg/FollowerParams.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS actionlib actionlib_msgs diagnostic_msgs diagnostic_updater dynamic_reconfigure
    geometry_msgs move_base_msgs nav_msgs nodelet omni_description omni_hw omni_msgs pluginlib roscpp
    rosgraph_msgs sensor_msgs std_srvs tf2 tf2_geometry_msgs tf2_ros visualization_msgs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# ROS-free core: kinematics, base controller and odometry, trajectory and PID follower, goal
# checks, command mux, teleop, joystick events, pose fusion, the global planner on an
# occupancy grid and its path checks, the kinematic calibration, the wheel test and runaway stop,
# the wiring identification, the latency matcher, the lockstep scheduler (the URDF is read by omni_description_urdf).
add_library(${PROJECT_NAME}_core
  src/base_controller.cpp src/command_mux.cpp src/follower.cpp src/goal_lifecycle.cpp src/goal_validation.cpp
  src/grid_inflation.cpp src/grid_planner.cpp src/joy_publishing.cpp src/joystick.cpp
  src/kinematic_calibration.cpp src/kinematics.cpp src/latency_matcher.cpp src/lockstep_scheduler.cpp
  src/navigator.cpp
  src/occupancy_grid.cpp src/path_check.cpp src/path_goal.cpp src/path_trajectory.cpp src/pid.cpp
  src/pose_fusion.cpp src/robot_footprint.cpp src/runaway_detector.cpp src/safety_clock.cpp src/teleop.cpp
  src/trajectory.cpp src/wheel_calibration.cpp src/wheel_test.cpp src/wiring_identification.cpp)

# Thin ROS layer and its nodelet / node shells.
add_library(${PROJECT_NAME}_ros src/control_loop.cpp src/follower_ros.cpp src/limit_params.cpp)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelets src/control_loop_nodelet.cpp src/follower_nodelet.cpp
  src/pose_fusion_nodelet.cpp
  src/teleop_nodelet.cpp src/teleop_ros.cpp)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(control_loop_node src/control_loop_node.cpp)
target_link_libraries(control_loop_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
add_executable(follower_node src/follower_node.cpp)
target_link_libraries(follower_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

# Pose fusion and teleop, each in its own process: a nodelet loader with the one nodelet.
add_executable(pose_fusion_node src/standalone_nodelet.cpp)
target_compile_definitions(pose_fusion_node PRIVATE NODE_NAME="pose_fusion" NODELET_TYPE="${PROJECT_NAME}/PoseFusion")
target_link_libraries(pose_fusion_node ${catkin_LIBRARIES})
add_executable(teleop_node src/standalone_nodelet.cpp)
target_compile_definitions(teleop_node PRIVATE NODE_NAME="teleop" NODELET_TYPE="${PROJECT_NAME}/Teleop")
target_link_libraries(teleop_node ${catkin_LIBRARIES})
# Built with the plugin library they load, so that neither runs without its nodelet.
add_dependencies(pose_fusion_node ${PROJECT_NAME}_nodelets)
add_dependencies(teleop_node ${PROJECT_NAME}_nodelets)

# The camera -> /cmd_vel latency of the running system.
add_executable(latency_probe src/latency_probe.cpp)
target_link_libraries(latency_probe ${PROJECT_NAME}_core ${catkin_LIBRARIES})
install(TARGETS latency_probe RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Joystick driver (/joy as the joy package's joy_node); teleop_node is above.
add_executable(joy_node src/joy_driver.cpp src/joy_node.cpp)
target_link_libraries(joy_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})

# identify_wiring: the wheels' wiring from body motions (check_wheels --camera runs it).
add_executable(identify_wiring src/identify_wiring.cpp)
target_link_libraries(identify_wiring ${PROJECT_NAME}_core ${omni_description_LIBRARIES})
install(TARGETS identify_wiring RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# calibrate_kinematics: drives the calibration pattern and fits the wheel geometry (the fit is
# the core's).
add_executable(calibrate_kinematics src/calibrate_kinematics.cpp)
target_link_libraries(calibrate_kinematics ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(calibrate_kinematics ${catkin_EXPORTED_TARGETS})
install(TARGETS calibrate_kinematics joy_node teleop_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS control_loop_node follower_node pose_fusion_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/check_wheels scripts/manual_patterns.py scripts/pattern
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The URDF under test is the real one, from the sibling description package.
  set(OMNI_URDF "${CMAKE_CURRENT_SOURCE_DIR}/../omni_description/urdf/omni.urdf")
  catkin_add_gtest(test_${PROJECT_NAME}_core
    test/test_teleop.cpp test/test_joy_publishing.cpp
    test/test_base_controller.cpp test/test_joystick.cpp test/test_kinematics.cpp
    test/test_trajectory.cpp test/test_follower.cpp test/test_goal_lifecycle.cpp test/test_goal_validation.cpp
    test/test_path_goal.cpp test/test_path_trajectory.cpp test/test_pose_fusion.cpp test/test_runaway_detector.cpp
    test/test_safety_clock.cpp test/test_wheel_test.cpp test/test_wiring_identification.cpp
    test/test_latency_matcher.cpp test/test_kinematic_calibration.cpp test/test_lockstep_scheduler.cpp)
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core ${omni_description_LIBRARIES} gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_core PRIVATE OMNI_URDF_PATH="${OMNI_URDF}")

  # The global planner: optimality against exact shortest paths, refusals, inflation (the
  # robot's radius from the URDF), the replanning and braking decisions.
  catkin_add_gtest(test_${PROJECT_NAME}_planner
    test/test_grid_inflation.cpp test/test_grid_planner.cpp test/test_path_check.cpp test/test_navigator.cpp)
  target_link_libraries(test_${PROJECT_NAME}_planner ${PROJECT_NAME}_core ${omni_description_LIBRARIES} gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_planner PRIVATE OMNI_URDF_PATH="${OMNI_URDF}")

  # Benchmarks are built with the tests and run by `make bench`, never as tests.
  find_package(benchmark REQUIRED)
  catkin_add_executable_with_gtest(bench_path_trajectory test/bench_path_trajectory.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(bench_path_trajectory ${PROJECT_NAME}_core benchmark::benchmark)
  add_dependencies(tests bench_path_trajectory)
  catkin_add_executable_with_gtest(bench_planner test/bench_planner.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(bench_planner ${PROJECT_NAME}_core benchmark::benchmark)
  add_dependencies(tests bench_planner)

  add_rostest(test/control_loop.test)
  add_rostest(test/bad_parameters.test)
  add_rostest(test/joystick_fifo.test)
  # The patterns' geometry and the tool's arguments: a plain unittest, no master.
  catkin_run_tests_target(pyunit test_patterns pyunit-test_patterns.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_patterns.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_patterns.xml")
  # The wiring check's findings and the tool's arguments: a plain unittest, no master.
  catkin_run_tests_target(pyunit test_wheel_check pyunit-test_wheel_check.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_wheel_check.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_wheel_check.xml")
  # The tests that run on the simulator (omni_sim), drive it in lockstep (omni_system.sim_client)
  # or start whole launch files are omni_system's.
endif()
