# server: the broker library (sessions, recording) and the wavebroker executable.
add_library(wb_server STATIC
  accuracy_monitor.cpp
  wave_arrival.cpp
  active_absorption.cpp
  boundary_sampler.cpp
  recorder.cpp
  session_logic.cpp
  session_control.cpp
  session_services.cpp
  session_resume.cpp
  two_way_coupling.cpp
  scene_plan.cpp
  session.cpp
  broker.cpp
  control_client.cpp
  cli_input.cpp
  control_secret.cpp
  resume_record.cpp
)
target_include_directories(wb_server PUBLIC ${WAVEBROKER_ROOT} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(wb_server PUBLIC WAVEBROKER_VERSION="${PROJECT_VERSION}")  # kBrokerName
target_link_libraries(wb_server PUBLIC
  wb_protocol wb_wave_sources wb_common
  Boost::boost spdlog::spdlog ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES} Threads::Threads)

add_executable(wavebroker main.cpp)
target_link_libraries(wavebroker PRIVATE wb_server CLI11::CLI11)
