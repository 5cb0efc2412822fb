#!/usr/bin/env bash
# run_fuzz.sh DIR SECONDS
# Builds tests/fuzz/fuzz_urdf with clang (libFuzzer + ASan + UBSan) in DIR and
# fuzzes loadUrdfFromString<4,3> for SECONDS seconds.  The seed corpus in
# tests/fuzz/corpus is read but never written: new inputs go to DIR/corpus,
# crash reproducers to DIR/artifacts/.  Exit status: 0 if no crash, the
# fuzzer's non-zero status otherwise (also for build failures).
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS" >&2
  exit 2
fi
DIR=$1
SECONDS_TO_RUN=$2
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
CXX_BIN=${CXX:-clang++}
case "$($CXX_BIN --version 2>/dev/null | head -1)" in
  *clang*) ;;
  *) echo "run_fuzz.sh: needs clang (CXX=$CXX_BIN is not clang)" >&2; exit 2 ;;
esac
JOBS=${JOBS:-2}

# A tiny wrapper project: quadctl as a subproject (no tests, so no other
# test area and no doctest is needed) plus tests/fuzz.  This keeps the
# fuzzer buildable even while another test area does not configure.
mkdir -p "$DIR/wrapper"
cat >"$DIR/wrapper/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.16)
project(quadctl_fuzz LANGUAGES CXX)
set(QUADCTL_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(QUADCTL_BUILD_BENCH OFF CACHE BOOL "" FORCE)
set(QUADCTL_BUILD_EXAMPLES OFF CACHE BOOL "" FORCE)
set(QUADCTL_BUILD_SIMBODY_DEMO OFF CACHE BOOL "" FORCE)
set(QUADCTL_FUZZ ON CACHE BOOL "" FORCE)
add_subdirectory("$SRC" quadctl)
set(QUADCTL_WARNINGS -Wall -Wextra -Werror)
add_subdirectory("$SRC/tests/fuzz" fuzz)
CMAKE
CXX=$CXX_BIN cmake -S "$DIR/wrapper" -B "$DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$DIR/configure.log" 2>&1 || {
  cat "$DIR/configure.log" >&2
  exit 1
}
cmake --build "$DIR" -j"$JOBS" --target fuzz_urdf

mkdir -p "$DIR/corpus" "$DIR/artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
set +e
"$DIR/fuzz/fuzz_urdf" -max_total_time="$SECONDS_TO_RUN" -max_len=32768 -timeout=10 \
  -rss_limit_mb=2048 -dict="$HERE/urdf.dict" -artifact_prefix="$DIR/artifacts/" -print_final_stats=1 \
  "$DIR/corpus" "$HERE/corpus"
status=$?
set -e
if [ $status -ne 0 ]; then
  echo "run_fuzz.sh: fuzzer exited with status $status; reproducers in $DIR/artifacts/" >&2
  ls -l "$DIR/artifacts/" >&2 || true
fi
exit $status
