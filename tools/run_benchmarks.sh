#!/bin/bash
# Runs every bench_* executable of the build; JSON results go to BUILD/benchmarks/.
set -eu
build=${1:-build}
out="$build/benchmarks"
mkdir -p "$out"
for bench in $(find "$build/devel/lib" -type f -name 'bench_*' -perm -u+x | sort); do
  name=$(basename "$bench")
  echo "== $name"
  "$bench" --benchmark_out="$out/$name.json" --benchmark_out_format=json
done
