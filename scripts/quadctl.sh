#!/usr/bin/env bash
# quadctl's one entry point on a fresh Debian 12 machine (root or sudo).
#   ./scripts/quadctl.sh demo   install packages, build, run the A1 Simbody demo
#   ./scripts/quadctl.sh test   install packages, build (-Werror), run every test,
#                               then the unit tests again under ASan + UBSan,
#                               and the URDF fuzzer for a bounded time
#   ./scripts/quadctl.sh deps   only install the Debian packages
# Environment: BUILD_DIR (default ./build), JOBS (default nproc),
#              FUZZ_SECONDS (default 30; 0 skips the fuzzer).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"
jobs="${JOBS:-$(nproc)}"

packages=(build-essential cmake libeigen3-dev liburdfdom-dev doctest-dev libsimbody-dev
          libbenchmark-dev python3-matplotlib clang)

deps() {
  local missing=()
  for p in "${packages[@]}"; do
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

configure_release() {
  cmake -S "$here" -B "$build/release" -DCMAKE_BUILD_TYPE=Release -DQUADCTL_WERROR=ON
  cmake --build "$build/release" -j"$jobs"
}

demo() {
  deps
  configure_release
  "$build/release/simbody_demo/quadctl_sim" --scenario all --out "$build/demo"
}

test_all() {
  deps
  echo "== Release build, -Wall -Wextra -Werror"
  configure_release
  echo "== all tests"
  (cd "$build/release" && ctest --output-on-failure -j"$jobs")
  echo "== unit tests under AddressSanitizer + UndefinedBehaviorSanitizer"
  cmake -S "$here" -B "$build/asan" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DQUADCTL_WERROR=ON \
        -DQUADCTL_SANITIZE=ON -DQUADCTL_BUILD_BENCH=OFF -DQUADCTL_BUILD_EXAMPLES=OFF \
        -DQUADCTL_BUILD_SIMBODY_DEMO=OFF -DQUADCTL_HEADER_CHECK=OFF
  cmake --build "$build/asan" -j"$jobs"
  (cd "$build/asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j"$jobs" -E '^(consumer|headers):')
  local secs="${FUZZ_SECONDS:-30}"
  if [ "$secs" -gt 0 ] && command -v clang++ >/dev/null 2>&1 && [ -x "$here/tests/fuzz/run_fuzz.sh" ]; then
    echo "== URDF loader fuzzer, ${secs} s"
    "$here/tests/fuzz/run_fuzz.sh" "$build/fuzz" "$secs"
  fi
  echo "== all test stages passed"
}

case "${1:-}" in
  deps) deps ;;
  demo) demo ;;
  test) test_all ;;
  *) echo "usage: $0 {demo|test|deps}" >&2; exit 2 ;;
esac
