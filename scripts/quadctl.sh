#!/usr/bin/env bash
# quadctl's one entry point on a fresh Debian 12 machine (root or sudo).
#   ./scripts/quadctl.sh demo   install packages, build the Simbody demo (GCC,
#                               Release), run the paper's four experiments on
#                               the A1 and plot them into build/demo/
#   ./scripts/quadctl.sh test   install packages, then every test stage (what
#                               CI runs, warnings are errors everywhere):
#                                 1. GCC Release: Simbody demo, simulation
#                                    scenarios, downstream use
#                                 2. Clang Release: unit tests, benchmarks,
#                                    examples, header self-containment and
#                                    layering
#                                 3. Clang Debug + AddressSanitizer + UBSan:
#                                    unit tests
#                                 4. libFuzzer on the URDF loader
#                                 5. the Doxygen API reference (any
#                                    warning fails it)
#   ./scripts/quadctl.sh docs   the API reference alone: build/docs/html
#   ./scripts/quadctl.sh deps   only install the Debian packages
# Environment: BUILD_DIR (default ./build), JOBS (default nproc),
#              FUZZ_SECONDS (default 30; 0 skips the fuzzer).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"
jobs="${JOBS:-$(nproc)}"

packages=(build-essential cmake libeigen3-dev liburdfdom-dev doctest-dev libsimbody-dev)
# clang-14 does not depend on its sanitizer / libFuzzer runtime: ask for it.
test_packages=(clang libclang-rt-14-dev libbenchmark-dev doxygen)
demo_packages=(python3-matplotlib)

install_packages() {
  local missing=()
  for p in "$@"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    echo "== installing: ${missing[*]}"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

t_start=$(date +%s)
stage() { echo "== [$(( $(date +%s) - t_start )) s] $*"; }

# Unit-test folders; "sim" (Simbody scenarios) runs in the GCC stage.
unit_areas="spatial;dynamics;io;qp;planner;wbc;control;estimation"
sanitizer_env=(ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1)

demo() {
  install_packages "${packages[@]}" "${demo_packages[@]}"
  stage "build the Simbody demo (Release)"
  cmake -S "$here" -B "$build/demo-build" -DCMAKE_BUILD_TYPE=Release \
        -DQUADCTL_BUILD_TESTS=OFF -DQUADCTL_BUILD_BENCH=OFF
  cmake --build "$build/demo-build" -j"$jobs" --target quadctl_sim
  stage "run twist, turn, gaits and push on the A1"
  # The default plant is "realistic" (docs/robustness.md) and the default
  # controller the Pipeline on simulated sensors (docs/simulation.md); the
  # four targets are met there, but the demo is a demonstration, not a test
  # stage: a missed target is reported, not a script failure.
  "$build/demo-build/simbody_demo/quadctl_sim" --scenario all --out "$build/demo" ||
    echo "== some targets were missed on the realistic plant (see above and docs/robustness.md);" \
         "'--plant ideal' runs the controller's own model"
}

# docs/Doxyfile has WARN_AS_ERROR=FAIL_ON_WARNINGS: every warning is printed,
# then doxygen exits non-zero. Only the output directory is set here.
api_docs() {
  local out
  out="$(mkdir -p "$build/docs" && cd "$build/docs" && pwd)"  # absolute: doxygen runs in $here
  (cd "$here" && { cat docs/Doxyfile; echo "OUTPUT_DIRECTORY=$out"; } | doxygen -)
  echo "== API reference: $out/html/index.html"
}

test_all() {
  install_packages "${packages[@]}" "${test_packages[@]}"

  # The examples build and run in stage 2 only: each instantiates the whole
  # A1 stack, ~2 CPU-min apiece under GCC (~40 s under clang).
  stage "1/5 GCC Release -Wall -Wextra -Werror: demo, simulation tests, downstream use"
  CC=gcc CXX=g++ cmake -S "$here" -B "$build/ci-gcc" -DCMAKE_BUILD_TYPE=Release -DQUADCTL_WERROR=ON \
        -DQUADCTL_BUILD_BENCH=OFF -DQUADCTL_BUILD_EXAMPLES=OFF -DQUADCTL_HEADER_CHECK=OFF "-DQUADCTL_TEST_AREAS=sim"
  cmake --build "$build/ci-gcc" -j"$jobs"
  (cd "$build/ci-gcc" && ctest --output-on-failure -j"$jobs")

  # Both clang stages build the tests as unity builds (each test executable's
  # files in one translation unit: the headers are parsed and the templates
  # instantiated once per test, not once per file; test_controller + test_qp
  # under ASan 191 -> 92 CPU-s). The header check opts out (one header per
  # unit is its point); the GCC stage and the demo keep one unit per file.
  stage "2/5 Clang Release -Wall -Wextra -Werror: unit tests, benchmarks, examples, header checks"
  CC=clang CXX=clang++ cmake -S "$here" -B "$build/ci-clang" -DCMAKE_BUILD_TYPE=Release -DQUADCTL_WERROR=ON \
        -DCMAKE_UNITY_BUILD=ON -DQUADCTL_BUILD_SIMBODY_DEMO=OFF "-DQUADCTL_TEST_AREAS=$unit_areas;headers"
  cmake --build "$build/ci-clang" -j"$jobs"
  (cd "$build/ci-clang" && ctest --output-on-failure -j"$jobs" -E '^consumer:')

  # -O0: half the compile time of -O1 under ASan, and the tests still take
  # about a minute (the 10^6-step planner test builds at -O1 regardless).
  stage "3/5 Clang Debug + AddressSanitizer + UndefinedBehaviorSanitizer: unit tests"
  CC=clang CXX=clang++ cmake -S "$here" -B "$build/ci-asan" -DCMAKE_BUILD_TYPE=Debug \
        "-DCMAKE_CXX_FLAGS_DEBUG=-O0 -gline-tables-only" -DQUADCTL_WERROR=ON -DQUADCTL_SANITIZE=ON -DCMAKE_UNITY_BUILD=ON \
        -DQUADCTL_BUILD_BENCH=OFF -DQUADCTL_BUILD_EXAMPLES=OFF -DQUADCTL_BUILD_SIMBODY_DEMO=OFF \
        "-DQUADCTL_TEST_AREAS=$unit_areas"
  cmake --build "$build/ci-asan" -j"$jobs"
  (cd "$build/ci-asan" && env "${sanitizer_env[@]}" ctest --output-on-failure -j"$jobs" -E '^consumer:')

  local secs="${FUZZ_SECONDS:-30}"
  if [ "$secs" -gt 0 ]; then
    stage "4/5 URDF loader fuzzer (libFuzzer + ASan + UBSan), ${secs} s"
    CXX=clang++ "$here/tests/fuzz/run_fuzz.sh" "$build/fuzz" "$secs"
  fi
  stage "5/5 Doxygen API reference, warnings are errors"
  api_docs
  stage "all test stages passed"
}

case "${1:-}" in
  deps) install_packages "${packages[@]}" "${test_packages[@]}" "${demo_packages[@]}" ;;
  demo) demo ;;
  test) test_all ;;
  docs) install_packages doxygen; api_docs ;;
  *) echo "usage: $0 {demo|test|docs|deps}" >&2; exit 2 ;;
esac
