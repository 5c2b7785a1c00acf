# sph_client: the SPH core (sph/: kernel, equations, solver, open boundaries, bodies; no
# networking, no files), the case runner (case/: case files, geometry, outputs, the run loop and
# its coupling to the broker through the client library) and the sph_client executable.
add_library(wb_sph STATIC
  sph/parallel.cpp
  sph/tait_eos.cpp
  sph/cell_list.cpp
  sph/interaction.cpp
  sph/time_step.cpp
  sph/integrators.cpp
  sph/lattice_fill.cpp
  sph/ghost_interpolation.cpp
  sph/wall_correction.cpp
  sph/rigid_body.cpp
  sph/damping_zone.cpp
  sph/particle_shifting.cpp
  sph/solver.cpp
  sph/gauges.cpp
  sph/boundary_values.cpp
  sph/buffer_zone.cpp
  sph/open_boundary.cpp
)
target_include_directories(wb_sph PUBLIC ${WAVEBROKER_ROOT})
target_link_libraries(wb_sph PUBLIC wb_common Eigen3::Eigen Threads::Threads)

add_library(wb_sph_client STATIC
  stand_in.cpp
  case/geometry.cpp
  case/case_keys.cpp
  case/case_physics.cpp
  case/case_scene.cpp
  case/case_bodies.cpp
  case/case_coupling.cpp
  case/case_file.cpp
  case/vtk_writer.cpp
  case/table_output.cpp
  case/run_outputs.cpp
  case/case_run.cpp
  case/coupled_boundaries.cpp
  case/floating_bodies.cpp
)
target_include_directories(wb_sph_client PUBLIC ${WAVEBROKER_ROOT} ${HDF5_INCLUDE_DIRS})
target_link_libraries(wb_sph_client PUBLIC wb_sph wb_coupling_client wb_protocol wb_wave_theory
  wb_common spdlog::spdlog ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})

add_executable(sph_client main.cpp)
target_link_libraries(sph_client PRIVATE wb_sph_client CLI11::CLI11)
