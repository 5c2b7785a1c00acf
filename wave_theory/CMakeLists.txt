# wave_theory: the wave-theory pieces that the broker, the SPH client and the tools share, with
# no wave source in them: the linear dispersion relation, the start-up ramp, piston wavemaker
# transfer (Biesel, Madsen), zero-up-crossing analysis and the reading of measured time series.
# A solver that needs a paddle signal links this, not wb_wave_sources (FNPF model included).
add_library(wb_wave_theory STATIC
  dispersion.cpp
  ramp.cpp
  zero_crossing.cpp
  time_series.cpp
  piston_wavemaker.cpp
)
target_include_directories(wb_wave_theory PUBLIC ${WAVEBROKER_ROOT} ${HDF5_INCLUDE_DIRS})
target_link_libraries(wb_wave_theory PUBLIC wb_common ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
