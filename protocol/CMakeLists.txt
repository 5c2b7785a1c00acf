# protocol: framing and message codec, pure functions over byte buffers (no sockets).
add_library(wb_protocol STATIC
  crc32.cpp
  frame.cpp
  json_payload.cpp
  codec.cpp
  step_codec.cpp
  rules.cpp
  protocol_error.cpp
)
target_include_directories(wb_protocol PUBLIC ${WAVEBROKER_ROOT})
target_link_libraries(wb_protocol PUBLIC wb_common nlohmann_json::nlohmann_json)
# Linked into the shared client library (client/).
set_target_properties(wb_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
