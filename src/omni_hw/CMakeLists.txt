cmake_minimum_required(VERSION 3.0.2)
project(omni_hw)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS diagnostic_updater geometry_msgs nav_msgs omni_description omni_msgs pluginlib
  roscpp sensor_msgs std_msgs)
find_package(Eigen3 REQUIRED)
find_package(Boost REQUIRED)  # header-only: boost::crc for the CUnet checks
find_package(PkgConfig REQUIRED)
# libsodium: the CUnet blocks' HMAC-SHA-256 tags, nonces and the key's locked memory.
pkg_check_modules(SODIUM REQUIRED libsodium)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS diagnostic_updater geometry_msgs nav_msgs omni_description omni_msgs pluginlib roscpp sensor_msgs
    std_msgs
  DEPENDS Boost EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS})

# ROS-free core: handles, loop-back fake, pacing and timing, the motor model, and the CUnet
# shim: memory, frames, links, the motor-driver protocol, authentication and the hardware
# interface.
add_library(${PROJECT_NAME}_core
  src/cunet_bus.cpp src/cunet_endpoint.cpp src/cunet_frame.cpp src/cunet_key.cpp src/cunet_memory.cpp
  src/cunet_robot_hw.cpp src/faulty_link.cpp src/in_process_bus.cpp src/loop_timing.cpp
  src/motor_model.cpp src/motor_protocol.cpp src/robot_hw.cpp src/secure_session.cpp src/shm_link.cpp
  src/udp_link.cpp)
target_include_directories(${PROJECT_NAME}_core SYSTEM PUBLIC ${SODIUM_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_core rt ${SODIUM_LDFLAGS})

# Thin ROS layer: the CUnet and motor parameters.
add_library(${PROJECT_NAME}_ros src/cunet_params.cpp src/motor_params_ros.cpp)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

# The loop-back fake and the CUnet hardware as plugins the control loop loads by name
# (hardware_plugins.xml).
add_library(${PROJECT_NAME}_plugins src/hardware_plugins.cpp)
target_link_libraries(${PROJECT_NAME}_plugins ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_plugins ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
# rosrun omni_hw cunet_keygen FILE: a new bus key (ROS-free).
add_executable(cunet_keygen src/cunet_keygen.cpp)
target_link_libraries(cunet_keygen ${PROJECT_NAME}_core)

install(TARGETS cunet_keygen RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY doc DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES hardware_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# libFuzzer targets for the CUnet frame decoder and the authenticated blocks (`make fuzz`
# configures a clang build with this option; see tools/fuzz.sh). Off by default: they need
# clang and its fuzzer runtime.
option(${PROJECT_NAME}_FUZZ "Build the libFuzzer targets fuzz_cunet_frame, fuzz_cunet_blocks (clang only)" OFF)
if(${PROJECT_NAME}_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "${PROJECT_NAME}_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_executable(fuzz_cunet_frame
    src/cunet_endpoint.cpp src/cunet_frame.cpp src/cunet_memory.cpp src/motor_protocol.cpp
    test/fuzz_cunet_frame.cpp)
  add_executable(fuzz_cunet_blocks
    src/cunet_bus.cpp src/cunet_key.cpp src/cunet_memory.cpp src/motor_protocol.cpp src/secure_session.cpp
    test/fuzz_cunet_blocks.cpp)
  foreach(fuzzer fuzz_cunet_frame fuzz_cunet_blocks)
    target_compile_options(${fuzzer} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    target_include_directories(${fuzzer} SYSTEM PRIVATE ${SODIUM_INCLUDE_DIRS})
    target_link_libraries(${fuzzer} -fsanitize=fuzzer,address,undefined rt ${SODIUM_LDFLAGS})
  endforeach()
  install(TARGETS fuzz_cunet_blocks fuzz_cunet_frame RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME}_core
    test/test_loop_timing.cpp test/test_motor_model.cpp test/test_robot_hw.cpp
    test/test_cunet.cpp test/test_secure_session.cpp test/test_cunet_key.cpp test/test_shm_link.cpp)
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core gtest_main)

  # Benchmarks are built with the tests and run by `make bench`, never as tests.
  find_package(benchmark REQUIRED)
  catkin_add_executable_with_gtest(bench_loop_jitter test/bench_loop_jitter.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(bench_loop_jitter ${PROJECT_NAME}_core benchmark::benchmark)
  add_dependencies(tests bench_loop_jitter)
endif()
