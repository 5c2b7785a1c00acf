# libFuzzer targets (clang only); configured by scripts/fuzz.sh with WAVEBROKER_BUILD_FUZZ=ON.
# frame_decoder_fuzz needs the protocol only; session_fuzz the broker library.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WAVEBROKER_BUILD_FUZZ needs clang++ (CXX=clang++)")
endif()
add_executable(frame_decoder_fuzz frame_decoder_fuzz.cpp)
target_link_libraries(frame_decoder_fuzz PRIVATE wb_protocol)
target_link_options(frame_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
if(NOT WAVEBROKER_PROTOCOL_ONLY)
  add_executable(session_fuzz session_fuzz.cpp)
  target_link_libraries(session_fuzz PRIVATE wb_server)
  target_link_options(session_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
