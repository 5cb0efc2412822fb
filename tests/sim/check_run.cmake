# Run quadctl_sim and check its exit code and metrics.json.
#   cmake -DEXE=... -DARGS="a;b;c" -DOUT=dir -DEXPECT=pass|fall -P check_run.cmake
# pass: exit code 0, metrics.json "pass": true and "fell": false.
# fall: exit code 1, metrics.json "fell": true (the fall detector works and
#       a fall fails the run).
cmake_minimum_required(VERSION 3.16)  # policies NEW (CMP0054: quoted if() arguments are not variables)
file(REMOVE ${OUT}/metrics.json)
execute_process(COMMAND ${EXE} ${ARGS} --out ${OUT} RESULT_VARIABLE rc)
if(NOT EXISTS ${OUT}/metrics.json)
  message(FATAL_ERROR "no ${OUT}/metrics.json (exit code ${rc})")
endif()
file(READ ${OUT}/metrics.json m)
string(REGEX MATCH "\"pass\": (true|false)" _p "${m}")
set(m_pass "${CMAKE_MATCH_1}")
string(REGEX MATCH "\"fell\": (true|false)" _f "${m}")
set(m_fell "${CMAKE_MATCH_1}")
string(REGEX MATCH "\"failures\": \\[[^]]*\\]" failures "${m}")
if(EXPECT STREQUAL "pass")
  if(NOT rc EQUAL 0 OR NOT m_pass STREQUAL "true" OR NOT m_fell STREQUAL "false")
    message(FATAL_ERROR "scenario failed: exit code ${rc}, pass ${m_pass}, fell ${m_fell}, ${failures}")
  endif()
elseif(EXPECT STREQUAL "fall")
  if(NOT rc EQUAL 1 OR NOT m_fell STREQUAL "true")
    message(FATAL_ERROR "a fall was expected and must fail the run: exit code ${rc}, fell ${m_fell}")
  endif()
else()
  message(FATAL_ERROR "EXPECT must be pass or fall")
endif()
message(STATUS "ok: exit code ${rc}, pass ${m_pass}, fell ${m_fell}")
