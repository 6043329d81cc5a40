cmake_minimum_required(VERSION 3.0.2)
project(omni_hw)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS roscpp)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES omni_hw_core omni_hw_ros
  CATKIN_DEPENDS roscpp
)

# ROS-free core: handles, loop-back fake, pacing and timing.
add_library(omni_hw_core src/robot_hw.cpp src/loop_timing.cpp)
target_include_directories(omni_hw_core PUBLIC include)

# Thin ROS layer: picks the hardware from parameters.
add_library(omni_hw_ros src/hardware_factory.cpp)
target_include_directories(omni_hw_ros PUBLIC include)
target_include_directories(omni_hw_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(omni_hw_ros omni_hw_core ${catkin_LIBRARIES})
add_dependencies(omni_hw_ros ${catkin_EXPORTED_TARGETS})

install(TARGETS omni_hw_core omni_hw_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_omni_hw_core test/test_robot_hw.cpp test/test_loop_timing.cpp)
  target_link_libraries(test_omni_hw_core omni_hw_core gtest_main)

  # Benchmarks are built with the tests and run by `make bench`, never as tests.
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_loop_jitter test/bench_loop_jitter.cpp)
    target_link_libraries(bench_loop_jitter omni_hw_core benchmark::benchmark)
    set_target_properties(bench_loop_jitter PROPERTIES EXCLUDE_FROM_ALL TRUE)
    add_dependencies(tests bench_loop_jitter)
  endif()
endif()
