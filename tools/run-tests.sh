#!/usr/bin/env bash
# The test command (README, .ci/run): installs what is missing, builds with warnings as errors,
# runs every ctest test (GCC RelWithDebInfo), then builds the Debian package from that build and
# tests it installed (tools/package/package-test.sh), then builds again with ASan+UBSan and runs
# the tests again, then builds the libFuzzer targets with clang and fuzzes each for
# BOLTER_FUZZ_SECONDS (default 30), then builds every installed program with clang in Release,
# warnings as errors. Each stage prints how long it took.
#
#   tools/run-tests.sh               # all five stages
#   tools/run-tests.sh --no-package  # without the package stage
#   tools/run-tests.sh --no-asan     # without the sanitizer stage
#   tools/run-tests.sh --no-fuzz     # without the fuzz stage
#   tools/run-tests.sh --no-builds   # without the build-configuration stage
#   tools/run-tests.sh --asan-only   # the sanitizer stage only
#   tools/run-tests.sh --fuzz-only   # the fuzz stage only
#   tools/run-tests.sh --builds-only # the build-configuration stage only
#   extra arguments after -- go to ctest (e.g. -- -R transport -L unit)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

main=1 package=1 asan=1 fuzz=1 builds=1 ctest_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --no-package) package=0 ;;
    --no-asan) asan=0 ;;
    --no-fuzz) fuzz=0 ;;
    --no-builds) builds=0 ;;
    --asan-only) main=0; package=0; fuzz=0; builds=0 ;;
    --fuzz-only) main=0; package=0; asan=0; builds=0 ;;
    --builds-only) main=0; package=0; asan=0; fuzz=0 ;;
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
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tools/sanitizers/lsan.supp}
  # Tests labelled "timing" assert real-time behaviour that a Debug+ASan build cannot keep up
  # with on two cores, and "long" ones run minutes of plant time that it would take several
  # times as long over; the main stage runs them.
  [ ${#ctest_args[@]} -gt 0 ] || ctest_args=(-LE "timing|long")
  stage "asan+ubsan" build-asan -DCMAKE_BUILD_TYPE=Debug -DBOLTER_SANITIZE=ON \
    -DBOLTER_WERROR=ON -DBOLTER_BUILD_BENCHMARKS=OFF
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
if [ $builds = 1 ]; then
  # The compiler no stage above builds every installed program with: clang, in Release, warnings
  # as errors (the fuzz stage builds only its targets with clang). GCC builds everything in the
  # main stage (RelWithDebInfo: NDEBUG, as Release) and in the sanitizer stage (Debug); a GCC
  # Release build differs from the main stage's only in -O3's optimiser warnings, which are not
  # errors unless BOLTER_WERROR is on. The tree is removed afterwards (disk).
  echo "=== build: clang Release (build-clang-release)"
  t0=$(date +%s)
  cmake -S . -B build-clang-release -G Ninja -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release -DBOLTER_WERROR=ON >/dev/null
  cmake --build build-clang-release -j "$jobs" --target bolter-bin-links
  elapsed "build: clang Release: every installed program built in" "$t0"
  rm -rf build-clang-release
fi
