find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(eiquadprog CONFIG REQUIRED)  # the weighted-QP comparison in test_wbc
find_package(Ceres REQUIRED)  # the reference leg IK in test_planning
include(GoogleTest)

# The tests' own code at other flags than the code they test: the asan preset compiles test/ at
# -O1 (a third less compile time per file under the sanitizers) and the libraries and programs at
# -O2, so the sanitized controller keeps its speed.
set(PRONK_TEST_COMPILE_OPTIONS "" CACHE STRING "compile options for test/ only, after the build type's")
if(PRONK_TEST_COMPILE_OPTIONS)
  separate_arguments(pronk_test_options UNIX_COMMAND "${PRONK_TEST_COMPILE_OPTIONS}")
  add_compile_options(${pronk_test_options})
endif()

# Fixtures shared by tests and benchmarks: bundled robots, random trees, random states.
add_library(pronk_test_support STATIC support/random_robot.cpp support/robot_variants.cpp)
target_include_directories(pronk_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_test_support PUBLIC pronk::model GTest::gtest)
target_compile_definitions(pronk_test_support PRIVATE PRONK_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
pronk_target_warnings(pronk_test_support)

# pronk_unit_test(<name> SOURCES ... LIBS ...): a gtest program whose cases are ctest tests
# labelled `unit`.
function(pronk_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  pronk_target_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS unit
                       ENVIRONMENT "PRONK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# pronk_benchmark(<name> SOURCES ... LIBS ...): a Google Benchmark program; ctest runs it once,
# briefly, under the label `bench` so that it cannot rot. Real figures: run it by hand.
function(pronk_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  pronk_target_warnings(${name})
  add_test(NAME ${name}.smoke COMMAND ${name} --benchmark_min_time=0.01)
  set_tests_properties(${name}.smoke PROPERTIES LABELS bench
                       ENVIRONMENT "PRONK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

pronk_unit_test(test_model
  SOURCES unit/test_model_dynamics.cpp unit/test_model_kinematics.cpp unit/test_model_loading.cpp
          unit/test_leg_geometry.cpp
  LIBS pronk_test_support)
# Published quadruped URDFs, as their makers ship them: example-robot-data (PyPI, cmeel).
find_path(PRONK_EXAMPLE_ROBOT_DATA robots/anymal_c_simple_description/urdf/anymal.urdf
          PATH_SUFFIXES share/example-robot-data REQUIRED)
target_compile_definitions(test_model PRIVATE PRONK_EXAMPLE_ROBOT_DATA="${PRONK_EXAMPLE_ROBOT_DATA}")
pronk_unit_test(test_model_no_alloc
  SOURCES unit/test_model_no_alloc.cpp support/alloc_counter.cpp
  LIBS pronk_test_support)
pronk_benchmark(bench_model SOURCES bench/bench_model.cpp LIBS pronk_test_support)
pronk_benchmark(bench_wbc SOURCES bench/bench_wbc.cpp LIBS pronk::wbc pronk_test_support)

# The bundled URDFs pass urdfdom's own checker.
# Debian's (liburdfdom-tools), not the copy under the pip prefix that Pinocchio's wheels bring,
# whose libraries are not on the loader's path.
find_program(CHECK_URDF check_urdf NO_CMAKE_PATH NO_CMAKE_ENVIRONMENT_PATH REQUIRED)
foreach(robot a30 m9)
  add_test(NAME check_urdf.${robot} COMMAND ${CHECK_URDF} ${PROJECT_SOURCE_DIR}/config/robots/${robot}.urdf)
  set_tests_properties(check_urdf.${robot} PROPERTIES LABELS unit)
endforeach()

# pronkctl joy's gamepad logic (the device itself: gamepad_uinput).
pronk_unit_test(test_gamepad SOURCES unit/test_gamepad.cpp LIBS pronk_gamepad)

# pronk-model's JSON checked by an independent reader.
add_test(NAME pronk_model_cli COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_pronk_model_cli.py
                                      $<TARGET_FILE:pronk-model> ${PROJECT_SOURCE_DIR}/config/robots)
set_tests_properties(pronk_model_cli PROPERTIES LABELS unit)

# The model against Pinocchio (PyPI, test only) on the bundled and the published robots.
add_test(NAME model_reference COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_model_reference.py
                                      $<TARGET_FILE:pronk-model> ${PROJECT_SOURCE_DIR})
set_tests_properties(model_reference PROPERTIES LABELS unit)

# firmware_if: codecs and bus budget.
pronk_unit_test(test_firmware_if
  SOURCES unit/test_mit_protocol.cpp unit/test_imu_protocol.cpp unit/test_bus_budget.cpp
          unit/test_udp_frame_codec.cpp
  LIBS pronk::firmware_if pronk::runtime pronk_test_support)

# CAN transports: the same conformance cases over the userspace bus (in a network namespace of
# its own, label `bus`) and over SocketCAN on real vcan (natively or in a VM, label `vcan`).
add_executable(can_echo_node support/can_echo_node.cpp)
target_link_libraries(can_echo_node PRIVATE pronk::firmware_if)
pronk_target_warnings(can_echo_node)
add_library(pronk_test_process STATIC support/child_process.cpp)
target_include_directories(pronk_test_process PUBLIC ${PROJECT_SOURCE_DIR})
pronk_benchmark(bench_can SOURCES bench/bench_can.cpp LIBS pronk::firmware_if pronk_test_process)
add_dependencies(bench_can can_echo_node)
add_executable(test_can_transport bus/test_can_transport.cpp)
target_link_libraries(test_can_transport PRIVATE pronk::firmware_if pronk_test_process GTest::gtest_main)
pronk_target_warnings(test_can_transport)
add_dependencies(test_can_transport can_echo_node)
set(PRONK_TEST_ENV "PRONK_SOURCE_DIR=${PROJECT_SOURCE_DIR};PRONK_TEST_BIN_DIR=${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME can_transport.udp COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:test_can_transport>)
set_tests_properties(can_transport.udp PROPERTIES LABELS bus
                     ENVIRONMENT "${PRONK_TEST_ENV};PRONK_TEST_BUS=udp:239.74.163.2:23200")
add_test(NAME can_transport.vcan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/run-on-vcan $<TARGET_FILE:test_can_transport>)
set_tests_properties(can_transport.vcan PROPERTIES LABELS vcan SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL ON
                     ENVIRONMENT "${PRONK_TEST_ENV};PRONK_TEST_BUS=vcan0")

# python-can on the userspace bus, talking to a Pronk node both ways.
add_test(NAME python_can_interop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns ${PRONK_PYTHON}
         ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_python_can_interop.py $<TARGET_FILE:can_echo_node>)
set_tests_properties(python_can_interop PROPERTIES LABELS bus)

# The DBC files: current with the codec tables, and read by cantools exactly as Pronk encodes.
add_executable(can_vectors support/can_vectors.cpp)
target_link_libraries(can_vectors PRIVATE pronk::model pronk::firmware_if)
pronk_target_warnings(can_vectors)
add_test(NAME dbc_cantools COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_dbc_cantools.py
         $<TARGET_FILE:pronk-dbc> $<TARGET_FILE:can_vectors> ${PROJECT_SOURCE_DIR})
set_tests_properties(dbc_cantools PROPERTIES LABELS unit)

# ODrive CANSimple: the codec, its budget, and the controller's side against the emulator's axis.
pronk_unit_test(test_odrive SOURCES unit/test_odrive.cpp LIBS pronk::sim pronk::runtime pronk_test_support)

# sim: the ODE world against the model and physics.
pronk_unit_test(test_sim
  SOURCES unit/test_sim_world.cpp unit/test_sim_drivers.cpp unit/test_sim_world_config.cpp
  LIBS pronk::sim pronk_test_support)

# The emulator closed over CAN in lockstep: over the userspace bus (netns, with LCM) and over
# real vcan (natively or in the VM).
add_library(pronk_lockstep_client STATIC support/lockstep_client.cpp)
target_include_directories(pronk_lockstep_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pronk_lockstep_client PUBLIC pronk::model pronk::firmware_if)
add_executable(test_emulator bus/test_emulator.cpp)
target_link_libraries(test_emulator PRIVATE pronk::sim pronk::lcm pronk_lockstep_client pronk_test_process
                      pronk_test_support GTest::gtest_main)
pronk_target_warnings(test_emulator)
add_dependencies(test_emulator pronk-emulator)
add_test(NAME emulator.udp COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:test_emulator>)
set_tests_properties(emulator.udp PROPERTIES LABELS bus TIMEOUT 300 ENVIRONMENT
  "${PRONK_TEST_ENV};PRONK_TEST_BUS=udp:239.74.163.2:23400;PRONK_TEST_LCM=udpm://239.255.76.67:7667?ttl=0")
# Over vcan the tests of the bus: those of the simulated world alone (suite EmulatorWorld: a slope,
# a push, the IMU's noise, a badly set-up robot) run over the userspace bus only, 73 s fewer of the
# VM's 474.
add_test(NAME emulator.vcan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/run-on-vcan $<TARGET_FILE:test_emulator>
         --gtest_filter=-EmulatorWorld.*)
set_tests_properties(emulator.vcan PROPERTIES LABELS vcan SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL ON
                     ENVIRONMENT "${PRONK_TEST_ENV};PRONK_TEST_BUS=vcan0")

# pronk-bringup against the emulator in real time over the userspace bus: what a scan finds.
add_executable(test_bringup bus/test_bringup.cpp)
target_link_libraries(test_bringup PRIVATE pronk::bringup pronk::sim pronk_test_process pronk_test_support
                      GTest::gtest_main)
pronk_target_warnings(test_bringup)
add_dependencies(test_bringup pronk-bringup)
add_test(NAME bringup COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:test_bringup>
         --gtest_filter=-BringupDirections.*:BringupJog.*)
set_tests_properties(bringup PROPERTIES LABELS bus TIMEOUT 300 ENVIRONMENT
  "${PRONK_TEST_ENV};PRONK_TEST_BUS=udp:239.74.163.2:24400")
# The moves and the jog go by the wall clock (the tool's command rate, the emulator's real time): label
# wallclock, out of the sanitizer run, where the emulator falls behind the wall.
add_test(NAME bringup_directions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:test_bringup>
         --gtest_filter=BringupDirections.*:BringupJog.*)
set_tests_properties(bringup_directions PROPERTIES LABELS "bus;wallclock" TIMEOUT 300 ENVIRONMENT
  "${PRONK_TEST_ENV};PRONK_TEST_BUS=udp:239.74.163.2:24400")
pronk_unit_test(test_bringup_units SOURCES unit/test_bringup_calibrate.cpp unit/test_bringup_check.cpp
  unit/test_bringup_operator.cpp
  LIBS pronk::bringup pronk_test_support)
# Bad arguments: one clear error, exit 2.
add_test(NAME bringup_bad_args COMMAND pronk-bringup ${PROJECT_SOURCE_DIR}/config/robots/a30.yaml scan --last-id 200)
set_tests_properties(bringup_bad_args PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "must be 1 <= first <= last <= 127")
add_test(NAME controller_bad_torque_scale COMMAND pronk-controller ${PROJECT_SOURCE_DIR}/config/robots/a30.yaml
                                                     --torque-scale 0.05)
set_tests_properties(controller_bad_torque_scale PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
                     "--torque-scale: must be 0.1..1")
add_test(NAME bringup_no_posture COMMAND pronk-bringup ${PROJECT_SOURCE_DIR}/config/robots/anymal_b.yaml calibrate)
set_tests_properties(bringup_no_posture PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "defines no calibration posture")
add_test(NAME bringup_bad_step COMMAND pronk-bringup ${PROJECT_SOURCE_DIR}/config/robots/a30.yaml directions --step 2)
set_tests_properties(bringup_bad_step PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "--step: must be in")

# The controller's periodic path beside an in-process emulator: no allocation after start-up.
add_executable(test_controller_loop bus/test_controller_loop.cpp support/alloc_counter.cpp)
target_link_libraries(test_controller_loop PRIVATE pronk::runtime pronk::planning pronk::sim pronk_test_support GTest::gtest_main)
pronk_target_warnings(test_controller_loop)
add_test(NAME controller_loop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:test_controller_loop>)
set_tests_properties(controller_loop PROPERTIES LABELS bus TIMEOUT 300 ENVIRONMENT "${PRONK_TEST_ENV}")

# lcm-spy's Java types against the Python and C++ ones.
add_test(NAME lcm_jar COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_lcm_jar.py ${PROJECT_SOURCE_DIR}
                              ${PROJECT_BINARY_DIR})
set_tests_properties(lcm_jar PROPERTIES LABELS unit)

# pronk_process_test(<name> [ARGS ...] [LABELS ...]): a Python test of the processes
# (pronk-emulator, pronk-controller, pronkctl) in a network namespace of its own:
# test/tools/test_NAME.py <tools dir> <source dir> <build dir> [ARGS], labels LABELS (default bus).
function(pronk_process_test name)
  cmake_parse_arguments(ARG "" "" "ARGS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS bus)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns ${PRONK_PYTHON}
           ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_${name}.py $<TARGET_FILE_DIR:pronk-controller>
           ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${ARG_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 300)
endfunction()

# lcm-spy as a person sees it: in Xvfb on a live run, every channel listed and decoded (read back
# from a screenshot), and a decoded view opened. Label wallclock, as pronkctl_sim.
pronk_process_test(lcm_spy ARGS ${CMAKE_CURRENT_BINARY_DIR}/lcm_spy.png LABELS bus wallclock)
# Both processes on their default clocks work together; mismatched clocks are named.
pronk_process_test(default_clocks)
# Sim commands from the command line: pronkctl sim, the emulator's validation and answer. It and
# lcm_spy wait on a lockstep pair by the wall clock (1 s to settle, 10 s for pronkctl stand): label
# wallclock, left out of the sanitizer run, where on a loaded machine 10 s of the wall were 1 s of
# the robot's.
pronk_process_test(pronkctl_sim LABELS bus wallclock)
# A gamepad as the kernel sees one (uinput, in the VM where this kernel has none): pronkctl joy's
# commands for both layouts.
add_test(NAME gamepad_uinput COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/run-with uinput
                                     ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns ${PRONK_PYTHON}
                                     ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_gamepad_uinput.py
                                     $<TARGET_FILE_DIR:pronkctl> ${PROJECT_BINARY_DIR})
set_tests_properties(gamepad_uinput PROPERTIES LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL ON)
# The 3-D view in headless Chromium (log and live) and the MCAP export read back (label python: no
# compiled code of ours runs, so the sanitizer run leaves it out).
pronk_process_test(pronk_view ARGS ${CMAKE_CURRENT_BINARY_DIR}/pronk-view LABELS bus python)
# The HIL report (limits, units, segments, ZMP margin) and its plots, on one short scenario (label
# hil: a scenario run, as hil_replay).
pronk_process_test(hil_plots ARGS ${CMAKE_CURRENT_BINARY_DIR}/hil-plots LABELS hil)
# A lockstep scenario run twice gives the same ground truth and plans, bit for bit (label hil: two
# scenario runs, about 20 s).
pronk_process_test(hil_replay LABELS hil)
# tools/pronk-sweep: a small sweep on this machine and on a Dask cluster the test starts on
# loopback; the table, the plots, resuming after a Ctrl-C, a failed point not retried (label hil:
# nine lockstep runs of a short trot, too slow under the sanitizers).
# Label slow too, out of the default run until its Ctrl-C case is made deterministic: whether the
# point under way when the Ctrl-C comes dies by the signal, ends with exit 1, or runs on to the end
# depends on timing (two CI runs of three on this machine disagreed).
pronk_process_test(sweep LABELS hil slow)
set_tests_properties(sweep PROPERTIES TIMEOUT 900)
# Operator commands end to end: pronkctl, LCM, the controller's safety and validation. Its commands
# go by the wall clock into a lockstep controller (pronkctl's `move --for 4`), so it judges a walk
# only where the controller keeps up with the wall: label wallclock, left out of the sanitizer run
# (there, beside lcm_spy and pronk_view, 4 s of the wall were 0.8-1.4 s of walking).
pronk_process_test(operator_commands LABELS bus wallclock)
# pronk-bringup jog in a real terminal (tmux), keys typed into it, against the real-time emulator
# (label wallclock: the jog's speed is by the wall clock).
pronk_process_test(bringup_jog LABELS bus wallclock)
# pronk-bringup calibrate against the real-time emulator on the jig, with every kind of zero
# error; then the robot set up as badly stands and trots on the offsets it wrote (pronk-hil), and
# does not on the config as it was.
# pronk-imu-bridge: a WitMotion-protocol IMU on a pseudo-terminal to Pronk IMU frames on the bus.
pronk_process_test(imu_bridge)
pronk_process_test(bringup_calibrate LABELS bus wallclock)
set_tests_properties(bringup_calibrate PROPERTIES TIMEOUT 900)
# pronk-robot init on the a30 and on published URDFs as shipped; two stand-ups on what it wrote.
pronk_process_test(pronk_robot ARGS ${PRONK_EXAMPLE_ROBOT_DATA})

# pronk-controller --rt-check on this machine, as root and as an ordinary user.
add_test(NAME rt_check COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_rt_check.py
         $<TARGET_FILE:pronk-controller> ${PROJECT_SOURCE_DIR})
set_tests_properties(rt_check PROPERTIES LABELS unit TIMEOUT 300)

# Ten minutes of real time: the controller's resident size stays flat (label slow).
add_test(NAME memory_flat COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns ${PRONK_PYTHON}
         ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_memory_flat.py $<TARGET_FILE_DIR:pronk-controller> ${PROJECT_SOURCE_DIR})
set_tests_properties(memory_flat PROPERTIES LABELS "slow;bus" TIMEOUT 900)

# bench_loop: the periodic path on recorded inputs (recorded live on the userspace bus: netns).
add_executable(bench_loop bench/bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE pronk::runtime pronk::sim pronk_test_support benchmark::benchmark)
target_include_directories(bench_loop PRIVATE ${PROJECT_SOURCE_DIR})
pronk_target_warnings(bench_loop)
add_test(NAME bench_loop.smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:bench_loop>
         --benchmark_min_time=0.05)
set_tests_properties(bench_loop.smoke PROPERTIES LABELS bench ENVIRONMENT "${PRONK_TEST_ENV}")

# HIL: emulator and controller as two processes over CAN in lockstep, one scenario run checked
# phase by phase; over the userspace bus (netns) and over real vcan (in a netns of its own,
# natively or in the VM). Over vcan with 3 s of standing before the push, not 10 (the world
# hil_standing_short): in the VM a simulated second took 20 to 35 s of wall time in CI runs.
add_executable(test_hil hil/test_standing.cpp)
target_link_libraries(test_hil PRIVATE pronk::lcm pronk::sim pronk_test_process pronk_test_support GTest::gtest_main)
pronk_target_warnings(test_hil)
add_dependencies(test_hil pronk-emulator pronk-controller)
add_test(NAME hil.udp COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:test_hil>)
set_tests_properties(hil.udp PROPERTIES LABELS hil TIMEOUT 600 ENVIRONMENT "${PRONK_TEST_ENV}")
add_test(NAME hil.vcan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/run-on-vcan
                               ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns
                               ${CMAKE_CURRENT_SOURCE_DIR}/support/with-vcan $<TARGET_FILE:test_hil>)
set_tests_properties(hil.vcan PROPERTIES LABELS "hil;vcan" SKIP_RETURN_CODE 77 TIMEOUT 1800 RUN_SERIAL ON
                     ENVIRONMENT "${PRONK_TEST_ENV};PRONK_TEST_BUS=vcan0;PRONK_TEST_WORLD=${PROJECT_SOURCE_DIR}/config/worlds/hil_standing_short.yaml")

# Locomotion scenarios (config/scenarios) by tools/pronk-hil: the CI subset (ci: in each file)
# natively on the userspace bus, and a short trot over real vcan (natively or in the VM; label
# slow: 5 minutes in the VM, where hil.vcan already closes the loop over vcan). The full suite is
# `tools/pronk-hil --all` (label slow here).
add_test(NAME hil.scenarios.udp COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns
                                        ${PROJECT_SOURCE_DIR}/tools/pronk-hil --ci --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/hil-ci)
set_tests_properties(hil.scenarios.udp PROPERTIES LABELS hil TIMEOUT 1500 RUN_SERIAL ON
                     ENVIRONMENT "${PRONK_TEST_ENV};PRONK_BUILD_DIR=${PROJECT_BINARY_DIR}")
add_test(NAME hil.scenario.vcan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/run-on-vcan
                                        ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns
                                        ${CMAKE_CURRENT_SOURCE_DIR}/support/with-vcan
                                        ${PROJECT_SOURCE_DIR}/tools/pronk-hil trot_short --bus vcan0 --wall-limit 1200
                                        --out ${CMAKE_CURRENT_BINARY_DIR}/hil-vcan)
set_tests_properties(hil.scenario.vcan PROPERTIES LABELS "hil;vcan;slow" SKIP_RETURN_CODE 77 TIMEOUT 1800 RUN_SERIAL ON
                     ENVIRONMENT "${PRONK_TEST_ENV};PRONK_BUILD_DIR=${PROJECT_BINARY_DIR}")
add_test(NAME hil.scenarios.all COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns
                                        ${PROJECT_SOURCE_DIR}/tools/pronk-hil --all --out ${CMAKE_CURRENT_BINARY_DIR}/hil-all)
set_tests_properties(hil.scenarios.all PROPERTIES LABELS "hil;slow" TIMEOUT 3600 RUN_SERIAL ON
                     ENVIRONMENT "${PRONK_TEST_ENV};PRONK_BUILD_DIR=${PROJECT_BINARY_DIR}")

# bench_sim needs the userspace bus, so it runs in a namespace of its own.
add_executable(bench_sim bench/bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE pronk::sim pronk_test_support benchmark::benchmark)
pronk_target_warnings(bench_sim)
add_test(NAME bench_sim.smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:bench_sim>
         --benchmark_min_time=0.05)
set_tests_properties(bench_sim.smoke PROPERTIES LABELS bench ENVIRONMENT "${PRONK_TEST_ENV}")
add_test(NAME pronk_emulator_cli COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_pronk_emulator_cli.py
         $<TARGET_FILE:pronk-emulator> ${PROJECT_SOURCE_DIR})
set_tests_properties(pronk_emulator_cli PROPERTIES LABELS unit)

# core/wbc
pronk_unit_test(test_wbc
  SOURCES unit/test_hierarchical_qp.cpp unit/test_whole_body_controller.cpp support/alloc_counter.cpp
  LIBS pronk::wbc pronk_test_support eiquadprog::eiquadprog)

# core/planning
pronk_unit_test(test_planning
  SOURCES unit/test_gait_and_polygons.cpp unit/test_com_spline.cpp unit/test_chain_qp.cpp unit/test_com_motion.cpp
          unit/test_foothold_qp.cpp unit/test_planner.cpp unit/test_terrain.cpp unit/test_turning.cpp
          support/alloc_counter.cpp
  LIBS pronk::planning pronk_test_support Ceres::ceres eiquadprog::eiquadprog)
pronk_unit_test(test_estimation
  SOURCES unit/test_state_estimator.cpp unit/test_slip_detector.cpp support/alloc_counter.cpp
  LIBS pronk::estimation pronk::planning pronk_test_support)
pronk_unit_test(test_runtime SOURCES unit/test_safety.cpp unit/test_operator_command.cpp unit/test_controller.cpp
  unit/test_rt_check.cpp support/alloc_counter.cpp
  LIBS pronk::runtime pronk_test_support)
pronk_benchmark(bench_planner SOURCES bench/bench_planner.cpp LIBS pronk::planning pronk_test_support)
# pronk-plan's LCM log, read back independently and drawn by tools/plot-plan.
add_test(NAME plot_plan COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_plot_plan.py
                                $<TARGET_FILE:pronk-plan> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(plot_plan PROPERTIES LABELS unit)
# The HIL metrics of smoothness against closed forms (label python, as pronk_view).
add_test(NAME hil_metrics COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_hil_metrics.py ${PROJECT_SOURCE_DIR})
set_tests_properties(hil_metrics PROPERTIES LABELS "unit;python")
# tools/bench-compare on one build against itself (it runs bench_model briefly: label bench).
add_test(NAME bench_compare COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_bench_compare.py
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(bench_compare PROPERTIES LABELS bench TIMEOUT 600)

# Bad input, one file per boundary (test/bad_input/README.md): every case is a defect once found.
pronk_unit_test(test_bad_input
  SOURCES bad_input/test_lcm_commands.cpp bad_input/test_lcm_sim_commands.cpp bad_input/test_urdf_files.cpp
  LIBS pronk::runtime pronk::sim pronk_test_support)
# Config and world files: the emulator's check of a world against the robot opens its buses (the
# userspace bus), so these run in a network namespace of their own.
add_executable(test_bad_config bad_input/test_config_files.cpp)
target_link_libraries(test_bad_config PRIVATE pronk::sim pronk_test_support GTest::gtest_main)
pronk_target_warnings(test_bad_config)
add_test(NAME bad_input.config_files COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:test_bad_config>)
set_tests_properties(bad_input.config_files PROPERTIES LABELS bus TIMEOUT 120 ENVIRONMENT "${PRONK_TEST_ENV}")
add_test(NAME bad_input.lcm_processes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns ${PRONK_PYTHON}
         ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/test_lcm_processes.py $<TARGET_FILE_DIR:pronk-controller>
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(bad_input.lcm_processes PROPERTIES LABELS bus TIMEOUT 300)
add_executable(test_bad_can_frames bad_input/test_can_frames.cpp)
target_link_libraries(test_bad_can_frames PRIVATE pronk::runtime pronk_test_support GTest::gtest_main)
pronk_target_warnings(test_bad_can_frames)
add_test(NAME bad_input.can_frames COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/in-netns $<TARGET_FILE:test_bad_can_frames>)
set_tests_properties(bad_input.can_frames PROPERTIES LABELS bus TIMEOUT 120 ENVIRONMENT "${PRONK_TEST_ENV}")
add_test(NAME bad_input.command_lines COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/test_command_lines.py
         $<TARGET_FILE_DIR:pronk-controller> ${PROJECT_SOURCE_DIR})
set_tests_properties(bad_input.command_lines PROPERTIES LABELS unit TIMEOUT 120)
# Scenario files: pronk-hil's validation, Python alone (label python, as pronk_view).
add_test(NAME bad_input.scenario_files COMMAND ${PRONK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/test_scenario_files.py
         ${PROJECT_SOURCE_DIR})
set_tests_properties(bad_input.scenario_files PROPERTIES LABELS "unit;python" TIMEOUT 300)
