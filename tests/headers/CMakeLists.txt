# Every public header compiles on its own (and twice: include guards), and
# no header includes a higher layer (docs/architecture.md).
file(GLOB_RECURSE _headers RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/quadctl/*.hpp)
set(_srcs)
foreach(h IN LISTS _headers)
  string(MAKE_C_IDENTIFIER "${h}" id)
  set(f ${CMAKE_CURRENT_BINARY_DIR}/self_contained/${id}.cpp)
  file(WRITE ${f}.in "#include \"${h}\"\n#include \"${h}\"\nint quadctl_header_${id}() { return 0; }\n")
  configure_file(${f}.in ${f} COPYONLY)
  list(APPEND _srcs ${f})
endforeach()
add_library(quadctl_headers_self_contained OBJECT ${_srcs})
target_link_libraries(quadctl_headers_self_contained PRIVATE quadctl::quadctl)
if(TARGET quadctl::urdf)
  target_link_libraries(quadctl_headers_self_contained PRIVATE quadctl::urdf)
endif()
target_compile_options(quadctl_headers_self_contained PRIVATE ${QUADCTL_WARNINGS} -O0)
# Parsing Eigen is most of the cost of these 48 compiles, so Eigen's modules
# come precompiled: the check is "self-contained given Eigen", which is what
# it is for (quadctl's own includes and the layer rule).
target_precompile_headers(quadctl_headers_self_contained PRIVATE
  <Eigen/Core> <Eigen/Geometry> <Eigen/Cholesky> <Eigen/Eigenvalues>)
# The compile above is the check; this test records that it happened and
# runs the layering rule.
add_test(NAME headers:self_contained_and_layered
  COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include/quadctl
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
