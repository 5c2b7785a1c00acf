# Tests: GoogleTest via CTest, bottom (codec) to top (two processes over loopback).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(GoogleTest)

# Every test finishes within a third of its timeout on 2 cores with another busy process: 120 s
# for the unit and short e2e tests (the longest takes about 7 s alone), 600 s for the physics runs
# of several seconds, labelled "long" (scripts/test.sh runs them after the others).
function(wb_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "LONG" "" "")
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE wb_server wb_sph_client GTest::gtest GTest::gmock GTest::gtest_main)
  if(T_LONG)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600 LABELS long)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
  endif()
endfunction()

wb_test(test_protocol protocol/test_frame.cpp protocol/test_codec.cpp protocol/test_rules.cpp)
# wave_theory links nothing of the broker: its tests link only it, which keeps it that way.
add_executable(test_wave_theory wave_theory/test_dispersion.cpp wave_theory/test_piston_wavemaker.cpp
  wave_theory/test_zero_crossing.cpp)
target_link_libraries(test_wave_theory PRIVATE wb_wave_theory GTest::gtest GTest::gtest_main)
target_compile_definitions(test_wave_theory PRIVATE WAVEBROKER_ROOT_DIR="${WAVEBROKER_ROOT}")
gtest_discover_tests(test_wave_theory DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
wb_test(test_wave_sources wave_sources/test_linear_wave.cpp
  wave_sources/test_stokes.cpp wave_sources/test_stream_function.cpp
  wave_sources/test_irregular_wave.cpp wave_sources/test_replay.cpp
  wave_sources/test_fnpf_numerics.cpp wave_sources/test_fnpf_model.cpp)
# Measured flume data is read where it lives (../shared/data), never copied into the project.
target_compile_definitions(test_wave_sources PRIVATE
  WAVEBROKER_SHARED_DATA="${WAVEBROKER_ROOT}/../shared/data" WAVEBROKER_ROOT_DIR="${WAVEBROKER_ROOT}")
wb_test(test_sph sph/test_kernel_eos.cpp sph/test_cell_list.cpp sph/test_interaction.cpp
  sph/test_integrators.cpp sph/test_hydrostatic_tank.cpp sph/test_wall_correction.cpp
  sph/test_open_boundary.cpp sph/test_rigid_body.cpp sph/test_damping_zone.cpp
  sph/test_particle_shifting.cpp)
wb_test(test_sph_case sph_case/test_geometry.cpp sph_case/test_case_file.cpp
  sph_case/test_outputs.cpp sph_case/test_case_run.cpp sph_case/test_floating_bodies.cpp)
target_compile_definitions(test_sph_case PRIVATE WAVEBROKER_ROOT_DIR="${WAVEBROKER_ROOT}")
wb_test(test_sph_case_long LONG sph_case/test_floating_bodies_long.cpp)
wb_test(test_server server/test_session_logic.cpp server/test_recorder.cpp server/test_broker.cpp
        server/test_active_absorption.cpp server/test_accuracy_monitor.cpp server/test_session_absorption.cpp
        server/test_wave_arrival.cpp server/test_two_way_coupling.cpp server/test_scene_plan.cpp
        server/test_cli_input.cpp)
wb_test(test_client client/test_c_api.cpp)
wb_test(test_e2e e2e/test_two_processes.cpp)
wb_test(test_hostile e2e/test_hostile.cpp)
wb_test(test_resume e2e/test_resume.cpp)
wb_test(test_e2e_long LONG e2e/test_coupled_flume.cpp e2e/test_resume_flume.cpp)
foreach(t test_e2e test_hostile test_resume test_e2e_long)
  target_compile_definitions(${t} PRIVATE
    WAVEBROKER_EXE="$<TARGET_FILE:wavebroker>"
    SPH_CLIENT_EXE="$<TARGET_FILE:sph_client>"
    PYTHON3_EXE="${Python3_EXECUTABLE}"
    PYTHON_CLIENT="${WAVEBROKER_ROOT}/examples/python_client.py"
    WAVEBROKER_ROOT_DIR="${WAVEBROKER_ROOT}")
  add_dependencies(${t} wavebroker sph_client)
endforeach()

# The client library as a user gets it: installed, and linked by programs outside the tree.
add_test(NAME InstalledClient.CAndCppProgramsLinkOnlyTheInstalledPackage
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_installed_client.sh ${CMAKE_BINARY_DIR})
set_tests_properties(InstalledClient.CAndCppProgramsLinkOnlyTheInstalledPackage PROPERTIES TIMEOUT 300)
# Every rule of protocol/PROTOCOL.md has a test (tests/protocol/rules_to_tests.md).
add_test(NAME ProtocolRules.EveryRuleHasATest
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/protocol/check_rule_table.py ${WAVEBROKER_ROOT})
# The Python client checks its own encoders against PROTOCOL.md's worked examples.
add_test(NAME PythonClient.WorkedExamplesOfTheText
         COMMAND ${Python3_EXECUTABLE} ${WAVEBROKER_ROOT}/examples/python_client.py --self-test)
