#!/bin/bash
# make fuzz: builds the CUnet frame decoder's libFuzzer target with clang (omni_hw alone,
# -Domni_hw_FUZZ=ON) in its own build folder and fuzzes it for FUZZ_SECONDS (default 60),
# starting from a corpus of valid frames. Prints libFuzzer's summary; exits non-zero on a crash.
set -eu
cd "$(dirname "$0")/.."
build=${FUZZ_BUILD_DIR:-build_fuzz}
seconds=${FUZZ_SECONDS:-60}
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_WHITELIST_PACKAGES=omni_hw -DCATKIN_ENABLE_TESTING=OFF \
  -Domni_hw_FUZZ=ON > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target fuzz_cunet_frame -- -j"$(nproc)"
fuzzer=$(find "$build" -type f -name fuzz_cunet_frame -perm -u+x | head -1)
corpus="$build/fuzz_corpus"
mkdir -p "$corpus"
# Seeds: a valid frame of each shape the bus uses (a command frame, a status frame, the
# whole memory), so the fuzzer starts past the checksum.
/usr/bin/python3 - "$corpus" <<'PY'
import struct, sys, zlib
def frame(addr, cycle, first, blocks):
    body = b'CU' + bytes([1, addr]) + struct.pack('<I', cycle) + bytes([first, len(blocks) // 8]) + blocks
    return body + struct.pack('<I', zlib.crc32(body) & 0xffffffff)
seeds = {'pc': frame(1, 7, 0, bytes(32)), 'driver': frame(2, 9, 8, bytes(range(16))),
         'whole': frame(1, 1, 0, bytes(512))}
for name, data in seeds.items():
    open('%s/seed_%s' % (sys.argv[1], name), 'wb').write(data)
PY
echo "fuzzing for ${seconds} s ..."
"$fuzzer" -max_total_time="$seconds" -print_final_stats=1 "$corpus" 2>&1 | tee "$build/fuzz.log" | tail -25
