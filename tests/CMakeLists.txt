find_package(doctest REQUIRED)
include(doctest)

# Compiled once per build and linked into every test: doctest's main and
# the counting operator new/delete (quadctl_test_support), and the A1-shaped
# control stack (quadctl_test_a1_stack: the most expensive templates;
# a1_stack.hpp makes test files use this copy). test_sim_harness links
# quadctl_sim's copy instead (NO_A1_STACK), so a build of the sim area alone
# (CI's GCC stage) compiles the stack once, not twice; EXCLUDE_FROM_ALL
# builds this one only when a test links it.
add_library(quadctl_test_flags INTERFACE)
target_link_libraries(quadctl_test_flags INTERFACE quadctl::quadctl doctest::doctest)
target_include_directories(quadctl_test_flags INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
# _GLIBCXX_ASSERTIONS: std::array / std::vector indexing is bounds-checked in
# every test (an out-of-range index aborts instead of reading garbage).
target_compile_definitions(quadctl_test_flags INTERFACE EIGEN_RUNTIME_NO_MALLOC _GLIBCXX_ASSERTIONS)
if(QUADCTL_SANITIZE)
  target_compile_options(quadctl_test_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(quadctl_test_flags INTERFACE -fsanitize=address,undefined)
endif()
add_library(quadctl_test_support OBJECT support/test_main.cpp support/alloc_counter.cpp)
# doctest's implementation and the replaced operator new stay in their own units.
set_target_properties(quadctl_test_support PROPERTIES UNITY_BUILD OFF)
target_link_libraries(quadctl_test_support PUBLIC quadctl_test_flags)
target_compile_options(quadctl_test_support PRIVATE ${QUADCTL_WARNINGS})
add_library(quadctl_test_a1_stack OBJECT EXCLUDE_FROM_ALL support/a1_stack.cpp)
target_link_libraries(quadctl_test_a1_stack PUBLIC quadctl_test_flags)
target_compile_options(quadctl_test_a1_stack PRIVATE ${QUADCTL_WARNINGS})

# quadctl_add_test(NAME SOURCES... [LIBS libs...] [SIMBODY] [NO_A1_STACK])
# One doctest executable per area; each TEST_CASE becomes a CTest test.
function(quadctl_add_test name)
  cmake_parse_arguments(T "SIMBODY;NO_A1_STACK" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE quadctl_test_support ${T_LIBS})
  if(NOT T_NO_A1_STACK)
    target_link_libraries(${name} PRIVATE quadctl_test_a1_stack)
  endif()
  target_compile_options(${name} PRIVATE ${QUADCTL_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    QUADCTL_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    QUADCTL_TEST_DATA_DIR="${CMAKE_CURRENT_FUNCTION_LIST_DIR}/data")
  if(T_SIMBODY)
    # Debian's SimTK is built without NDEBUG and changes class layout with it.
    # (The support library keeps the build type's NDEBUG: the two only differ
    # in whether Eigen's asserts are compiled in.)
    target_compile_options(${name} PRIVATE -UNDEBUG)
    target_link_libraries(${name} PRIVATE SimTKsimbody SimTKmath SimTKcommon)
  endif()
  # A test case that cannot run prints "SKIPPED: why" (doctest MESSAGE) and
  # CTest reports it as skipped, not passed.
  doctest_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
endfunction()

find_package(Simbody 3.7 QUIET)

set(QUADCTL_TEST_AREAS spatial dynamics io qp planner wbc control estimation headers fuzz sim
    CACHE STRING "Test folders to build (all by default; CI splits them between compilers)")
foreach(area IN LISTS QUADCTL_TEST_AREAS)
  # sim: only with Simbody, urdfdom and the quadctl_sim demo (simbody_demo/, added after tests/).
  if(area STREQUAL "sim" AND NOT (Simbody_FOUND AND TARGET quadctl::urdf AND QUADCTL_BUILD_SIMBODY_DEMO
                                   AND EXISTS ${PROJECT_SOURCE_DIR}/simbody_demo/CMakeLists.txt))
    continue()
  endif()
  if(area STREQUAL "headers" AND NOT QUADCTL_HEADER_CHECK)
    continue()
  endif()
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    message(FATAL_ERROR "QUADCTL_TEST_AREAS: there is no test folder tests/${area}")
  endif()
  add_subdirectory(${area})
endforeach()

# The package is usable both ways from a downstream project.
foreach(mode install subdirectory)
  add_test(NAME consumer:${mode}
    COMMAND ${CMAKE_COMMAND} -DQUADCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DQUADCTL_BUILD_DIR=${PROJECT_BINARY_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode} -DMODE=${mode}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
endforeach()
