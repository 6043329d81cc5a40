cmake_minimum_required(VERSION 3.0.2)
project(omni_hw)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS roscpp)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS roscpp
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# ROS-free core: handles, loop-back fake, pacing and timing.
add_library(${PROJECT_NAME}_core src/loop_timing.cpp src/robot_hw.cpp)

# Thin ROS layer: picks the hardware from parameters.
add_library(${PROJECT_NAME}_ros src/hardware_factory.cpp)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME}_core test/test_loop_timing.cpp test/test_robot_hw.cpp)
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core gtest_main)

  # Benchmarks are built with the tests and run by `make bench`, never as tests.
  find_package(benchmark REQUIRED)
  catkin_add_executable_with_gtest(bench_loop_jitter test/bench_loop_jitter.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(bench_loop_jitter ${PROJECT_NAME}_core benchmark::benchmark)
  add_dependencies(tests bench_loop_jitter)
endif()
