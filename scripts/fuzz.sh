#!/usr/bin/env bash
# Fuzzes the harnesses of fuzz/ (all, or those named) with libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer, SECONDS each (default 60), one after another:
#   scripts/fuzz.sh [SECONDS] [HARNESS...]     e.g. scripts/fuzz.sh 600 vrpn_stream
#   scripts/fuzz.sh --build-only
# Builds with clang-14 into build-fuzz/ (asserts on), fuzzes a working copy of each seed corpus
# in build-fuzz/corpus/NAME (the seeds in fuzz/corpus/NAME are read, never written), keeps
# crashing inputs in build-fuzz/artifacts/NAME/ and prints each harness's executions. Exits
# non-zero when a harness fails. SWARM_JOBS sets the build's parallelism (default: nproc).
set -euo pipefail
cd "$(dirname "$0")/.."

build_only=false
seconds=60
if [[ ${1:-} == --build-only ]]; then
  build_only=true
  shift
elif [[ ${1:-} =~ ^[0-9]+$ ]]; then
  seconds=$1
  shift
fi
harnesses=("$@")
if ((${#harnesses[@]} == 0)); then  # every harness: one seed corpus each
  for d in fuzz/corpus/*/; do harnesses+=("$(basename "$d")"); done
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache
                                          -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
mkdir -p build-fuzz
exec 9>build-fuzz/.build.lock
flock 9  # two fuzz.sh side by side: one builds, the other waits for it
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined"
flags+=" -fno-sanitize-recover=undefined"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 "${launcher[@]}" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DSWARM_FUZZ=ON -DSWARM_BUILD_TESTS=OFF -DSWARM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j"${SWARM_JOBS:-$(nproc)}" --target "${harnesses[@]/#/fuzz_}"
flock -u 9
$build_only && exit 0

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
for h in "${harnesses[@]}"; do
  mkdir -p "build-fuzz/corpus/$h" "build-fuzz/artifacts/$h"
  log="build-fuzz/fuzz-$h.log"
  echo "fuzz: $h for ${seconds} s (log: $log)"
  if build-fuzz/bin/"fuzz_$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$h/" \
       "build-fuzz/corpus/$h" "fuzz/corpus/$h" >"$log" 2>&1; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz: $h: ${execs:-?} executions in ${seconds} s, no failure"
  else
    echo "fuzz: $h FAILED; the input is in build-fuzz/artifacts/$h/, the trace in $log" >&2
    tail -n 40 "$log" >&2
    failed+=("$h")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz: failed: ${failed[*]}" >&2
  exit 1
fi
