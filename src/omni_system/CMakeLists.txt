cmake_minimum_required(VERSION 3.0.2)
project(omni_system)

# System-level package: no C++. It holds the launch files of the whole system, the
# seed-experiment monitor (`make demo`) and the integration rostests of the whole simulated
# system; all need every other package, so they live above them rather than inside omni_control.
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/seed_demo.py scripts/latency_probe.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The system's launch files (the repository's launch/ links to them).
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/seed_run.test)
  add_rostest(test/camera_loss.test)
  add_rostest(test/bad_inputs.test)
  add_rostest(test/stale_goal.test)
  add_rostest(test/diagnostics_agg.test)
  # tools/check_package_graph.py (make lint) on the real package.xml files and on copies that
  # break the layering. A plain unittest, no master: JUnit through rosunit.
  catkin_run_tests_target(pyunit test_package_graph pyunit-test_package_graph.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_package_graph.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_package_graph.xml")
endif()
