# Entry points of the omni stack. Every target does what it needs first.
SHELL := /bin/bash
# catkin, roslaunch and rostest need the system python3 (ROS modules), not pyenv's.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHONNOUSERSITE := 1

BUILD_DIR ?= build
JOBS ?= $(shell nproc)
BUILD_TYPE ?= RelWithDebInfo
CMAKE_ARGS ?=
# Inside the build folder by default, which catkin does not scan for packages.
PREFIX ?= $(CURDIR)/$(BUILD_DIR)/install
SUDO := $(shell [ "$$(id -u)" -eq 0 ] || echo sudo)

.PHONY: all deps build demo demo-manual demo-paths demo-obstacle test test-paths test-obstacles test-kinematics nav-eval latency bench lint install install-test asan soak clean fuzz graph

all: build

deps:
	@missing=$$(tools/missing_debs.sh deps.txt); \
	if [ -n "$$missing" ]; then \
	  echo "deps: installing $$missing"; \
	  $(SUDO) apt-get update && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y --no-install-recommends $$missing; \
	else echo "deps: every package in deps.txt is installed"; fi

build: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
	  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON $(CMAKE_ARGS)
	cmake --build $(BUILD_DIR) -- -j$(JOBS)

# The paper's seed experiment under camera feedback (plot and rosbag in output/demo/).
demo: build
	tools/demo.sh $(BUILD_DIR)

# The paper's manual patterns (forward, sideways, diagonal, spin, circle) on the simulated base.
demo-manual: build
	tools/manual_demo.sh $(BUILD_DIR)

# The manual patterns and more as camera-guided paths (follow_path); plots in output/demo_paths/.
demo-paths: build
	tools/demo_paths.sh $(BUILD_DIR)

# The seed run with a box midway: planned round it under camera feedback (plot in output/demo_obstacle/).
demo-obstacle: build
	tools/demo_obstacle.sh $(BUILD_DIR)

test: build
	tools/run_tests.sh $(BUILD_DIR)

# Every row of issue 17's path table through the simulated camera (make test runs two).
test-paths: build
	tools/test_paths.sh $(BUILD_DIR)

# The obstacle map against the simulator's truth over 24 seeded layouts (make test runs five).
test-obstacles: build
	tools/test_obstacles.sh $(BUILD_DIR)

# calibrate_kinematics on two simulated robots with wrong wheels (make test runs the first).
test-kinematics: build
	tools/test_kinematics.sh $(BUILD_DIR)

# Goals planned round 50 seeded random layouts, judged against the truth (make test runs three).
nav-eval: build
	tools/nav_eval.sh $(BUILD_DIR)

# The camera -> /cmd_vel latency at sim_speed 1 over a circle, by latency_probe, beside its baseline (45 s).
latency: build
	tools/latency.sh $(BUILD_DIR)

# The package graph first (tools/check_package_graph.py: no dependency upward), then catkin_lint.
lint: deps
	/usr/bin/python3 tools/check_package_graph.py src
	catkin_lint -W2 --strict src

# Installs the packages and the top-level launch files (share/omni_stack/launch).
install: build
	cmake -S . -B $(BUILD_DIR) -DCMAKE_INSTALL_PREFIX=$(PREFIX)
	cmake --build $(BUILD_DIR) --target install

# A clean clone installed to a fresh prefix; sim.launch from there alone must reach the seed
# goal. Its own target (a full build), not in `make test`.
install-test: deps
	tools/install_test.sh

clean:
	rm -rf $(BUILD_DIR) build_fuzz build_fuzz.configure.log build_asan

# The suite under ASan/UBSan in build_asan (slow: its own target, not in `make test`).
asan: deps
	tools/asan.sh

# One simulated hour of the whole system at full speed; checks that nothing grows.
soak: build
	tools/soak.sh $(BUILD_DIR)

# The README's node/topic graph, from its hand-kept source.
graph: deps
	dot -Tpng -Gdpi=80 docs/node_graph.dot -o docs/node_graph.png

# libFuzzer on the CUnet frame decoder (clang, its own build folder); FUZZ_SECONDS=60.
fuzz: deps
	tools/fuzz.sh

# Google Benchmarks, each beside its named baseline; results also in build/benchmarks/.
bench: build
	cmake --build $(BUILD_DIR) --target tests -- -j$(JOBS)
	tools/run_benchmarks.sh $(BUILD_DIR)
