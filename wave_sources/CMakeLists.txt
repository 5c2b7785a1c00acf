# wave_sources: eta(x,t), u(x,z,t), w(x,z,t) of the wave fields the broker serves.
add_library(wb_wave_sources STATIC
  wave_source.cpp
  linear_wave.cpp
  stokes_coefficients.cpp
  stokes_wave.cpp
  validity.cpp
  spec_keys.cpp
  stream_function_wave.cpp
  wave_spectrum.cpp
  irregular_wave.cpp
  replay_wave.cpp
  sample_table.cpp
  cross_fade.cpp
  source_factory.cpp
  fnpf/fd_stencil.cpp
  fnpf/bathymetry.cpp
  fnpf/sigma_grid.cpp
  fnpf/laplace_operator.cpp
  fnpf/gmres.cpp
  fnpf/block_tridiagonal.cpp
  fnpf/relaxation_zone.cpp
  fnpf/savitzky_golay.cpp
  fnpf/breaking_filter.cpp
  fnpf/fnpf_model.cpp
  fnpf/fnpf_record.cpp
  fnpf/fnpf_source.cpp
  fnpf/fnpf_spec.cpp
)
target_include_directories(wb_wave_sources PUBLIC ${WAVEBROKER_ROOT} ${HDF5_INCLUDE_DIRS})
target_link_libraries(wb_wave_sources PUBLIC wb_wave_theory wb_common nlohmann_json::nlohmann_json Eigen3::Eigen
  ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
