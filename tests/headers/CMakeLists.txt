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
# And every header after the common standard headers, in one translation
# unit: an unqualified call that argument-dependent lookup can resolve to a
# std function as well (io/urdf.hpp's quoted() vs std::quoted, <iomanip>)
# fails to compile here.
set(_after_std ${CMAKE_CURRENT_BINARY_DIR}/after_std_headers.cpp)
set(_txt "")
foreach(std_h algorithm array cmath cstdint functional iomanip iostream map memory numeric optional sstream string utility vector)
  string(APPEND _txt "#include <${std_h}>\n")
endforeach()
foreach(h IN LISTS _headers)
  string(APPEND _txt "#include \"${h}\"\n")
endforeach()
string(APPEND _txt "int quadctl_headers_after_std() { return 0; }\n")
file(WRITE ${_after_std}.in "${_txt}")
configure_file(${_after_std}.in ${_after_std} COPYONLY)
list(APPEND _srcs ${_after_std})
add_library(quadctl_headers_self_contained OBJECT ${_srcs})
# Never a unity build: one header per translation unit is the check.
set_target_properties(quadctl_headers_self_contained PROPERTIES UNITY_BUILD OFF)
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
