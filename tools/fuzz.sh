#!/bin/bash
# make fuzz: builds the CUnet libFuzzer targets with clang (omni_hw alone, -Domni_hw_FUZZ=ON)
# in its own build folder and fuzzes each for FUZZ_SECONDS (default 60): the frame decoder,
# from a corpus of valid frames, and the authenticated blocks (fuzz_cunet_blocks: arbitrary
# memory contents must never verify without the key). Prints libFuzzer's summaries; exits
# non-zero on a crash.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FUZZ_BUILD_DIR:-build_fuzz}
seconds=${FUZZ_SECONDS:-60}
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_WHITELIST_PACKAGES="omni_description;omni_msgs;omni_hw" -DCATKIN_ENABLE_TESTING=OFF \
  -Domni_hw_FUZZ=ON > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target fuzz_cunet_frame fuzz_cunet_blocks -- -j"$(nproc)"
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
echo "fuzz_cunet_frame: fuzzing for ${seconds} s ..."
"$fuzzer" -max_total_time="$seconds" -print_final_stats=1 "$corpus" 2>&1 | tee "$build/fuzz.log" | tail -25
blocks=$(find "$build" -type f -name fuzz_cunet_blocks -perm -u+x | head -1)
blocks_corpus="$build/fuzz_corpus_blocks"
mkdir -p "$blocks_corpus"
# Seeds: nothing changed (the sealed update must pass), and one byte changed.
printf '\000' > "$blocks_corpus/seed_unchanged"
printf '\001\000\000\000\000\000\000\000\001' > "$blocks_corpus/seed_one_byte"
echo "fuzz_cunet_blocks: fuzzing for ${seconds} s ..."
"$blocks" -max_total_time="$seconds" -print_final_stats=1 "$blocks_corpus" 2>&1 | tee "$build/fuzz_blocks.log" | tail -25
