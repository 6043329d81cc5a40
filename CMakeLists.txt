# Top-level CMakeLists.txt of the omni stack workspace.
#
# The repository root is a catkin workspace whose packages live in src/. This file
# follows catkin's toplevel.cmake: find catkin, then let catkin_workspace() order and
# add every package. `cmake -S . -B build` builds all of it with plain CMake.
# When the repository is instead cloned into the src/ of another workspace, catkin
# ignores this file (it has no package.xml) and builds the packages below it.
cmake_minimum_required(VERSION 3.0.2)
project(omni_stack_workspace)

set(CATKIN_TOPLEVEL TRUE)

# catkin's Python tools need the system interpreter, not a pyenv python3 on PATH.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python used by catkin")
endif()

# A build folder inside the source tree must not be scanned for package.xml files
# (an install space there would hold copies of them).
string(FIND "${CMAKE_BINARY_DIR}/" "${CMAKE_SOURCE_DIR}/" _binary_in_source)
if(_binary_in_source EQUAL 0 AND NOT CMAKE_BINARY_DIR STREQUAL CMAKE_SOURCE_DIR)
  file(WRITE "${CMAKE_BINARY_DIR}/CATKIN_IGNORE" "")
endif()

# As toplevel.cmake does: this flag makes catkin load its workspace macros.
set(CATKIN_TOPLEVEL_FIND_PACKAGE TRUE)
find_package(catkin REQUIRED NO_POLICY_SCOPE)
unset(CATKIN_TOPLEVEL_FIND_PACKAGE)
catkin_workspace()

# The top-level launch files are run by path (roslaunch launch/sim.launch) and are
# installed beside the packages. They link into omni_system/launch; the installed copies are
# the files themselves, which find everything through $(find ...).
file(GLOB _toplevel_launch "${CMAKE_SOURCE_DIR}/launch/*.launch")
foreach(_launch ${_toplevel_launch})
  get_filename_component(_real "${_launch}" REALPATH)
  get_filename_component(_name "${_launch}" NAME)
  install(FILES "${_real}" DESTINATION share/omni_stack/launch RENAME "${_name}")
endforeach()
