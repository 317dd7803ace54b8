#!/usr/bin/env bash
# The test command (README, .ci/run): installs what is missing, builds with warnings as errors,
# runs every ctest test (GCC RelWithDebInfo), then builds the Debian package from that build and
# tests it installed (tools/package/package-test.sh), then builds everything again with clang and
# ASan+UBSan (warnings as errors) and runs the tests again, then builds the libFuzzer targets
# with clang and fuzzes each for BOLTER_FUZZ_SECONDS (default 30). Each stage prints how long it
# took.
#
#   tools/run-tests.sh               # all four stages
#   tools/run-tests.sh --no-package  # without the package stage
#   tools/run-tests.sh --no-asan     # without the sanitizer stage
#   tools/run-tests.sh --no-fuzz     # without the fuzz stage
#   tools/run-tests.sh --asan-only   # the sanitizer stage only
#   tools/run-tests.sh --fuzz-only   # the fuzz stage only
#   extra arguments after -- go to ctest (e.g. -- -R transport -L unit)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

main=1 package=1 asan=1 fuzz=1 ctest_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-package) package=0 ;;
    --no-asan) asan=0 ;;
    --no-fuzz) fuzz=0 ;;
    --asan-only) main=0; package=0; fuzz=0 ;;
    --fuzz-only) main=0; package=0; asan=0 ;;
    --) shift; ctest_args=("$@"); break ;;
    -h|--help) sed -n 2,19p "$0"; exit 0 ;;
    *) echo "run-tests: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done

tools/setup-deps.sh
jobs=$(nproc)

elapsed() { echo "=== $1: $(( $(date +%s) - $2 )) s"; }

stage() {  # stage NAME BUILD_DIR CMAKE_ARGS...
  local name=$1 dir=$2 t0; shift 2
  t0=$(date +%s)
  echo "=== $name: configure and build ($dir)"
  cmake -S . -B "$dir" -G Ninja "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
  elapsed "$name: built in" "$t0"
  t0=$(date +%s)
  echo "=== $name: ctest"
  (cd "$dir" && ctest --output-on-failure -j "$jobs" --timeout 600 "${ctest_args[@]}")
  elapsed "$name: tested in" "$t0"
}

if [ $main = 1 ]; then
  tools/check-format.sh
  stage "main" build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBOLTER_WERROR=ON
fi
if [ $main = 1 ] && [ $package = 1 ]; then
  # The main stage's build, packaged, installed and run with the trees hidden, then removed.
  echo "=== package"
  t0=$(date +%s)
  tools/package/package-test.sh build
  elapsed "package: tested in" "$t0"
fi
if [ $asan = 1 ]; then
  # new_delete_type_mismatch=0: Fast DDS 2.9 (Debian's libfastrtps) deletes its
  # Statistics{Reader,Writer}Impl through a base of another size, which clang's ASan reports on
  # every Fast DDS endpoint deleted. In our own code, deleting a polymorphic object through a
  # base without a virtual destructor is a compile error instead (-Wall's
  # -Wdelete-non-virtual-dtor and -Wnon-virtual-dtor, warnings as errors). The transport sets
  # the same default in every program linking it (fast_backend.cpp, __asan_default_options);
  # here it also covers what does not.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tools/sanitizers/lsan.supp}
  # Tests labelled "timing" assert real-time behaviour that a Debug+ASan build cannot keep up
  # with on two cores, "long" ones run minutes of plant time that it would take several times
  # as long over, and "heavy" ones run a whole two-boom machine alone; the main stage runs them.
  # Built with clang, so that every target is also compiled by the second compiler with
  # warnings as errors (clang's diagnostics do not depend on the optimisation level, unlike
  # GCC's: the main stage's GCC build covers those); the fuzz stage uses clang too.
  [ ${#ctest_args[@]} -gt 0 ] || ctest_args=(-LE "timing|long|heavy")
  stage "asan+ubsan (clang)" build-asan -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=Debug -DBOLTER_SANITIZE=ON -DBOLTER_WERROR=ON -DBOLTER_BUILD_BENCHMARKS=OFF
fi
if [ $fuzz = 1 ]; then
  # Only the fuzz targets and what they link are built; the corpus they find stays in the build
  # tree (tests/fuzz/CMakeLists.txt). A finding fails the stage and leaves its crash-* input
  # in build-fuzz/tests/fuzz.
  echo "=== fuzz: configure and build (build-fuzz, clang)"
  t0=$(date +%s)
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBOLTER_FUZZ=ON -DBOLTER_WERROR=ON \
    -DBOLTER_BUILD_BENCHMARKS=OFF -DBOLTER_FUZZ_SECONDS="${BOLTER_FUZZ_SECONDS:-30}" >/dev/null
  targets=$(cd build-fuzz && ctest -N -L '^fuzz$' | sed -n 's/.*Test *#[0-9]*: fuzz_\(.*\)_run$/fuzz_\1/p')
  [ -n "$targets" ] || { echo "run-tests: no fuzz targets configured" >&2; exit 1; }
  # shellcheck disable=SC2086
  cmake --build build-fuzz -j "$jobs" --target $targets
  echo "=== fuzz: ctest (${BOLTER_FUZZ_SECONDS:-30} s per target)"
  (cd build-fuzz && ctest --output-on-failure -j "$jobs" -L '^fuzz$')
  elapsed "fuzz: built and fuzzed in" "$t0"
fi
