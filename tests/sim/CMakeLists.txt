# Simulation tests (Simbody).  Added by tests/CMakeLists.txt only when
# Simbody and quadctl::urdf are found and the Simbody demo is built.
#
# 1. test_sim_harness (doctest): the harness itself (standing, saturation,
#    q_des hold, push impulse, contact sensing, fall detection, the geared
#    rotor against the analytic one-joint case, the standup / outage gates).
# 2. CTest runs of quadctl_sim --no-plots into the build dir, checked by
#    check_run.cmake: a scenario passes only with exit code 0 and
#    metrics.json "pass": true, "fell": false, i.e. no fall and every target
#    of issue 6 met (thresholds in scenarios.hpp, not loosened here).
#    Full length unless noted below (about 5 min of CI's GCC stage on 2 cores).
# test_sim_harness links quadctl_sim's compiled A1 stack
# (simbody_demo/a1_stack.cpp, the same -UNDEBUG as this file) rather than
# compiling the tests' own copy. That copy is built without the tests'
# EIGEN_RUNTIME_NO_MALLOC and _GLIBCXX_ASSERTIONS: the harness's own code
# keeps them, the Controller's code it runs is quadctl_sim's, as in the demo.
quadctl_add_test(test_sim_harness test_sim_harness.cpp
  LIBS quadctl::urdf quadctl_sim_stack SIMBODY NO_A1_STACK)
target_include_directories(test_sim_harness PRIVATE ${PROJECT_SOURCE_DIR}/simbody_demo/include)

function(quadctl_sim_test name expect)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:quadctl_sim> "-DARGS=${ARGN}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}
            -DEXPECT=${expect} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600 LABELS sim)
endfunction()

# A collapsing robot must be detected as a fall, and a fall must fail the run.
quadctl_sim_test(sim_fall_is_a_failure fall --scenario;stand;--controller;limp;--no-plots)
# The fallback controller stands 5 s, contact forces summing to m g within 2 %.
quadctl_sim_test(sim_stand_fallback pass --scenario;stand;--controller;stand;--no-plots)

# The paper's experiments, with quadctl's Controller at its defaults, on
# the ideal plant (the controller's own model: "as good as before").
foreach(sc twist turn gaits push)
  quadctl_sim_test(sim_${sc}_ideal pass --scenario;${sc};--plant;ideal;--controller;quadctl;--no-plots;--log-every;5)
endforeach()
# On the realistic plant (plant.hpp: joint damping 1.5, Coulomb 0.25, rotor
# inertia 0.01, trunk -15 %, legs +5 %, link errors, torque-speed limit):
# standing stiffness >= 30 N m/rad in roll and pitch (ground-truth state),
# and twist, turn and push at full length through the Pipeline from
# simulated sensors (the default controller: contact and state estimation
# in the loop, gated on the estimate's velocity, height and tilt errors too;
# ~40 + 75 s CPU: the rotor bodies make this plant ~8x slower). gaits is cut
# at 12 s, after the 1.3 m/s trot-run plateau (every gait seen; 105 s CPU;
# the full 24 s is in the demo), push at its first kick and return window
# (4.6 s, 35 s CPU).
quadctl_sim_test(sim_stiffness_realistic pass --scenario;stiffness;--plant;realistic;--controller;quadctl;--no-plots;--log-every;10)
foreach(sc twist turn)
  quadctl_sim_test(sim_${sc}_realistic pass --scenario;${sc};--plant;realistic;--controller;pipeline;--no-plots;--log-every;10)
endforeach()
quadctl_sim_test(sim_gaits_realistic_short pass --scenario;gaits;--duration;12;--plant;realistic;--controller;pipeline;--no-plots;--log-every;10)
quadctl_sim_test(sim_push_realistic_short pass --scenario;push;--duration;4.6;--plant;realistic;--controller;pipeline;--no-plots;--log-every;10)
# Issue 9's push margin: one 20 N s side kick (0.1 s) while trotting in
# place (40 s CPU); scripts/push_margin.py scans every mode and direction
# for the first fall (docs/robustness.md).
quadctl_sim_test(sim_kick_trot_20_realistic pass --kick;trot;left;20;--plant;realistic;--controller;pipeline;--no-plots;--log-every;10)
# A corner of the envelope sweep (scripts/sweep.py --design corner runs turn,
# gaits and push at both corners; the full sweep is off CI): the shortened
# push at everything-low (no rotors, trunk -25 %; 5 s CPU) and at
# everything-high (damping 2.5, Coulomb 0.35, rotor 0.015, trunk +20 %,
# 3 kg payload 3 cm forward, 2 ticks of latency; 40 s CPU).
foreach(pl envelope-low envelope-high)
  quadctl_sim_test(sim_push_${pl}_short pass --scenario;push;--duration;4.6;--plant;${pl};--controller;pipeline;--no-plots;--log-every;10)
endforeach()
# Issue 10 through the Pipeline on the realistic plant (gates.hpp): standup =
# from lying on the folded legs to the nominal height (within 0.03 m at the
# hand-over, applied-torque steps <= 3 N m/tick), then trot in place 3 s on
# the estimate (32 s CPU); outage = the state stops for 50 ms mid-trot ->
# latched damping for a stale state, zero tau_ff and Kp after it (21 s CPU).
# (They replace the doctest test_pipeline_sim, ideal plant, same assertions.)
foreach(sc standup outage)
  quadctl_sim_test(sim_${sc}_realistic pass --scenario;${sc};--plant;realistic;--controller;pipeline;--no-plots;--log-every;10)
endforeach()

# The Go2 (issue 12: models/go2/go2.urdf, the same Controller defaults, the
# plant scaled to its actuators, robots.hpp): the four scenarios at full
# length on the ideal plant (about 40 s CPU in all); on the realistic plant
# (rotor bodies: about 8x slower) standing stiffness (10 s CPU) and push
# shortened to its first kick and the 3 s return window (30 s CPU). On the
# realistic plant twist misses its target and turn falls, as on the A1's;
# gaits and the full push pass but cost 190 and 60 s CPU (docs/simulation.md).
foreach(sc twist turn gaits push)
  quadctl_sim_test(sim_go2_${sc}_ideal pass --robot;go2;--scenario;${sc};--plant;ideal;--controller;quadctl;--no-plots;--log-every;5)
endforeach()
quadctl_sim_test(sim_go2_stiffness_realistic pass --robot;go2;--scenario;stiffness;--plant;realistic;--controller;quadctl;--no-plots;--log-every;10)
quadctl_sim_test(sim_go2_push_realistic_short pass --robot;go2;--scenario;push;--plant;realistic;--controller;pipeline;--duration;4.6;--no-plots;--log-every;10)

# CPU seconds per run on the CI machine (2 cores, both busy): CTest -j starts
# the most expensive first (its COST property; a fresh clone has no timing
# history), so the last minute of the stage is not one long run alone.
foreach(tc sim_gaits_realistic_short:73 sim_turn_realistic:66 sim_twist_realistic:57
           sim_push_envelope-high_short:36 sim_standup_realistic:35 sim_go2_push_realistic_short:35
           sim_kick_trot_20_realistic:34 sim_push_realistic_short:30 sim_outage_realistic:20
           sim_go2_gaits_ideal:19 sim_gaits_ideal:18 sim_go2_stiffness_realistic:11)
  string(REPLACE ":" ";" tc "${tc}")
  list(GET tc 0 t)
  list(GET tc 1 c)
  set_tests_properties(${t} PROPERTIES COST ${c})
endforeach()
