#!/usr/bin/env bash
# Runs the suite under sanitizers; zero findings is the pass mark.
#   scripts/sanitize.sh [asan] [tsan]      (default: both)
#  asan: AddressSanitizer (with LeakSanitizer) + UndefinedBehaviorSanitizer, build-asan/, the
#        quick and integration labels.
#  tsan: ThreadSanitizer, build-tsan/, the same labels but the fuzz/ corpus replays (the
#        single-threaded harnesses that asan covers).
# The tests' child processes are built the same way and inherit the options; every report, from
# the test or any child, also goes to build-*/sanitizer/ and fails the run, even when the test
# that caused it passed. Extra ctest arguments: SWARM_CTEST_ARGS (e.g. "-R deploy").
# SWARM_JOBS sets the build's and ctest's parallelism (default: nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

kinds=("$@")
((${#kinds[@]})) || kinds=(asan tsan)
jobs=${SWARM_JOBS:-$(nproc)}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache
                                          -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
status=0
for kind in "${kinds[@]}"; do
  dir=build-$kind
  case $kind in
    asan)
      flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
      tests=(-L 'quick|integration')
      ;;
    tsan)
      flags="-fsanitize=thread"
      tests=(-L 'quick|integration' -E '^fuzz_')
      ;;
    *)
      echo "sanitize: unknown kind '$kind' (asan or tsan)" >&2
      exit 2
      ;;
  esac
  flags="-O1 -g -fno-omit-frame-pointer $flags"
  start=$(date +%s)
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="${flags##* -O1 -g -fno-omit-frame-pointer }" \
    -DSWARM_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$dir" -j"$jobs"
  built=$(date +%s)
  reports="$PWD/$dir/sanitizer"
  rm -rf "$reports"
  mkdir -p "$reports"
  # log_path: each process writes its reports to its own file there (PREFIX.PID).
  export ASAN_OPTIONS="log_path=$reports/asan:detect_leaks=1:abort_on_error=1"
  export UBSAN_OPTIONS="log_path=$reports/ubsan:print_stacktrace=1:halt_on_error=1"
  export TSAN_OPTIONS="log_path=$reports/tsan:halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp"
  rc=0
  (cd "$dir" && ctest --output-on-failure -j"$jobs" --timeout 900 "${tests[@]}" \
     ${SWARM_CTEST_ARGS:-}) || rc=$?
  end=$(date +%s)
  found=$(find "$reports" -type f | wc -l)
  echo "sanitize: $kind: build $((built - start)) s, tests $((end - built)) s, ctest exit $rc, $found report file(s) in $reports"
  if ((found > 0)); then
    for f in "$reports"/*; do
      echo "== $f"
      head -n 60 "$f"
    done
  fi
  ((rc == 0 && found == 0)) || status=1
done
exit "$status"
