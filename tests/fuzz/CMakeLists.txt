# libFuzzer target for the URDF loader: only with -DQUADCTL_FUZZ=ON and clang.
#   CXX=clang++ cmake -S . -B build-fuzz -DQUADCTL_FUZZ=ON
#   cmake --build build-fuzz --target fuzz_urdf
#   build-fuzz/tests/fuzz/fuzz_urdf -dict=tests/fuzz/urdf.dict CORPUS_DIR tests/fuzz/corpus
# or tests/fuzz/run_fuzz.sh DIR SECONDS.
if(NOT QUADCTL_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "quadctl: QUADCTL_FUZZ needs clang (CXX=clang++), fuzz_urdf not built")
  return()
endif()
if(NOT TARGET quadctl::urdf)
  message(WARNING "quadctl: urdfdom not found, fuzz_urdf not built")
  return()
endif()
add_executable(fuzz_urdf fuzz_urdf.cpp)
target_link_libraries(fuzz_urdf PRIVATE quadctl::urdf)
target_compile_options(fuzz_urdf PRIVATE ${QUADCTL_WARNINGS} -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_urdf PRIVATE -fsanitize=fuzzer,address,undefined)
