#!/bin/bash
# make asan: the whole suite (every gtest and rostest of `make test`) built with
# AddressSanitizer and UndefinedBehaviorSanitizer in its own build folder. Every process
# of the run gets the sanitizer runtimes preloaded (Debian's nodelet manager and python load
# our instrumented libraries); reports go to build_asan/sanitizers/. Leak checking is off:
# the ROS client libraries keep singletons to exit. Exits non-zero on any failed test or
# any sanitizer report.
set -u
cd "$(dirname "$0")/.."
build=${ASAN_BUILD_DIR:-build_asan}
# Eigen frees through its own aligned allocator when built with ASan but through malloc
# without it; Debian's liborocos-kdl (under urdf) exports JacobiSVD instances built without,
# which the dynamic linker picks for our allocations too: one heap path for all, glibc's
# (x86-64 malloc, ASan's included, is 16-byte aligned).
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null || exit 1
cmake --build "$build" -- -j"$(nproc)" || exit 1
cmake --build "$build" --target tests -- -j"$(nproc)" || exit 1
reports="$PWD/$build/sanitizers"
rm -rf "$reports" && mkdir -p "$reports"
export ASAN_OPTIONS="detect_leaks=0:verify_asan_link_order=0:log_path=$reports/asan:suppressions=$PWD/tools/asan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:log_path=$reports/ubsan"
export LD_PRELOAD="$(gcc -print-file-name=libasan.so):$(gcc -print-file-name=libubsan.so)"
tools/run_tests.sh "$build"
status=$?
unset LD_PRELOAD
found=$(grep -lE "ERROR: AddressSanitizer|runtime error:" "$reports"/* 2>/dev/null)
if [ -n "$found" ]; then
  echo "asan: sanitizer reports:"
  for f in $found; do echo "== $f"; head -30 "$f"; done
  status=1
else
  echo "asan: no sanitizer reports"
fi
exit $status
