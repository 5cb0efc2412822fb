find_package(benchmark REQUIRED)
# -march=native by default; set it empty for valgrind/callgrind, which does
# not decode AVX-512 (SIGILL): cmake -DQUADCTL_BENCH_ARCH= ...
set(QUADCTL_BENCH_ARCH "-march=native" CACHE STRING "Architecture flags of the benchmarks")
separate_arguments(_bench_arch UNIX_COMMAND "${QUADCTL_BENCH_ARCH}")
function(quadctl_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE quadctl::quadctl benchmark::benchmark benchmark::benchmark_main)
  target_compile_options(${name} PRIVATE ${QUADCTL_WARNINGS} -O3 ${_bench_arch})
endfunction()
foreach(f IN ITEMS qp dynamics planner wbc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_${f}.cpp)
    quadctl_add_bench(bench_${f} bench_${f}.cpp)
  endif()
endforeach()
if(TARGET bench_dynamics)
  target_link_libraries(bench_dynamics PRIVATE quadctl::urdf)
endif()
# GCC 12 + -march=native (AVX-512) reports false maybe-uninitialized /
# array-bounds warnings inside Eigen 3.4's packet code (avx512fintrin.h:
# _mm512_extractf64x4_pd in the row-major GEMV kernel, 512-bit loads in
# dead branches of run-time-sized 3-vector assignments); they are not in
# quadctl code, so they are silenced for these targets only.
set(QUADCTL_AVX512_FALSE_POSITIVES)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(QUADCTL_AVX512_FALSE_POSITIVES -Wno-maybe-uninitialized -Wno-array-bounds)
endif()
# The A1 control stack, compiled once for bench_wbc and tick_replay.
add_library(quadctl_bench_stack OBJECT a1_stack.cpp)
target_link_libraries(quadctl_bench_stack PUBLIC quadctl::quadctl)
target_compile_options(quadctl_bench_stack PRIVATE ${QUADCTL_WARNINGS} -O3 ${_bench_arch} ${QUADCTL_AVX512_FALSE_POSITIVES})
if(TARGET bench_wbc)
  target_link_libraries(bench_wbc PRIVATE quadctl::urdf quadctl_bench_stack)
  target_compile_options(bench_wbc PRIVATE ${QUADCTL_AVX512_FALSE_POSITIVES})
endif()
# Pipeline (estimation + Controller) vs the Controller alone.
if(TARGET quadctl::urdf AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_pipeline.cpp)
  quadctl_add_bench(bench_pipeline bench_pipeline.cpp)
  target_link_libraries(bench_pipeline PRIVATE quadctl::urdf quadctl_bench_stack)
  target_compile_options(bench_pipeline PRIVATE ${QUADCTL_AVX512_FALSE_POSITIVES})
endif()
# Deterministic replay of the full control tick (plain main, prints JSON).
if(TARGET quadctl::urdf AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tick_replay.cpp)
  add_executable(tick_replay tick_replay.cpp)
  target_link_libraries(tick_replay PRIVATE quadctl::urdf quadctl_bench_stack)
  target_compile_options(tick_replay PRIVATE ${QUADCTL_WARNINGS} -O3 ${_bench_arch} ${QUADCTL_AVX512_FALSE_POSITIVES})
endif()

# Smoke run of the replay (numbers are not checked: shared machines are noisy):
# it must finish and never enter the safe mode.
if(TARGET tick_replay AND QUADCTL_BUILD_TESTS)
  add_test(NAME bench:tick_replay_smoke COMMAND tick_replay 300 20)
  set_tests_properties(bench:tick_replay_smoke PROPERTIES PASS_REGULAR_EXPRESSION "\"safe_mode_ticks\": 0,")
endif()
