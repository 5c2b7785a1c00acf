# sph_client: the coupling client library an SPH solver links to, the SPH core (sph/, no
# networking), the stand-alone case runner (case/: case files, geometry, outputs), and the
# sph_client executable.
add_library(wb_sph_client STATIC
  coupling_client.cpp
  stand_in.cpp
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
  case/geometry.cpp
  case/case_file.cpp
  case/vtk_writer.cpp
  case/table_output.cpp
  case/case_run.cpp
  case/coupled_boundaries.cpp
  case/floating_bodies.cpp
)
target_include_directories(wb_sph_client PUBLIC ${WAVEBROKER_ROOT} ${HDF5_INCLUDE_DIRS})
target_link_libraries(wb_sph_client PUBLIC wb_protocol wb_wave_theory wb_common spdlog::spdlog Eigen3::Eigen
  OpenMP::OpenMP_CXX ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})

add_executable(sph_client main.cpp)
target_link_libraries(sph_client PRIVATE wb_sph_client CLI11::CLI11)
