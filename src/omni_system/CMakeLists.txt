cmake_minimum_required(VERSION 3.0.2)
project(omni_system)

# System-level package: no C++. It holds the seed-experiment monitor (`make demo`) and the
# integration rostests of the whole simulated system; both need every other package, so
# they live above them rather than inside omni_control.
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/seed_demo.py scripts/latency_probe.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/seed_run.test)
  add_rostest(test/camera_loss.test)
  add_rostest(test/bad_inputs.test)
  add_rostest(test/stale_goal.test)
  add_rostest(test/diagnostics_agg.test)
endif()
