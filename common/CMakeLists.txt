# common: the small pieces every layer shares (user-input errors, typed JSON access, message text).
add_library(wb_common STATIC
  json_fields.cpp
  format.cpp
  json_argument.cpp
  file_access.cpp
)
target_include_directories(wb_common PUBLIC ${WAVEBROKER_ROOT})
target_link_libraries(wb_common PUBLIC nlohmann_json::nlohmann_json)
set_target_properties(wb_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
