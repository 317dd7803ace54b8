#!/usr/bin/env bash
# The test command (README, .ci/run): installs what is missing, builds with warnings as errors,
# runs every ctest test, then builds again with ASan+UBSan and runs the tests again.
#
#   tools/run-tests.sh              # both stages
#   tools/run-tests.sh --no-asan    # the main stage only
#   tools/run-tests.sh --asan-only  # the sanitizer stage only
#   extra arguments after -- go to ctest (e.g. -- -R transport -L unit)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

main=1 asan=1 ctest_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-asan) asan=0 ;;
    --asan-only) main=0 ;;
    --) shift; ctest_args=("$@"); break ;;
    -h|--help) sed -n 2,9p "$0"; exit 0 ;;
    *) echo "run-tests: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done

tools/setup-deps.sh
jobs=$(nproc)

stage() {  # stage NAME BUILD_DIR CMAKE_ARGS...
  local name=$1 dir=$2; shift 2
  echo "=== $name: configure and build ($dir)"
  cmake -S . -B "$dir" -G Ninja "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
  echo "=== $name: ctest"
  (cd "$dir" && ctest --output-on-failure -j "$jobs" --timeout 600 "${ctest_args[@]}")
}

if [ $main = 1 ]; then
  tools/check-format.sh
  stage "main" build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBOLTER_WERROR=ON
fi
if [ $asan = 1 ]; then
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  stage "asan+ubsan" build-asan -DCMAKE_BUILD_TYPE=Debug -DBOLTER_SANITIZE=ON \
    -DBOLTER_WERROR=ON -DBOLTER_BUILD_BENCHMARKS=OFF
fi
