# client: the coupling client a solver links to (C++ API coupling_client.hpp, C API wavebroker.h),
# protocol only. A shared library, so that C and Fortran programs link it without a C++ linker;
# installed with its headers and the CMake package wavebroker (target wavebroker::client).
add_library(wb_coupling_client SHARED
  coupling_client.cpp
  wavebroker_c.cpp
)
set_target_properties(wb_coupling_client PROPERTIES OUTPUT_NAME wavebroker_client
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(wb_coupling_client PUBLIC
  $<BUILD_INTERFACE:${WAVEBROKER_ROOT}> $<INSTALL_INTERFACE:include/wavebroker>)
target_link_libraries(wb_coupling_client PUBLIC nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:wb_protocol>)
add_library(wavebroker::client ALIAS wb_coupling_client)

# Installed: the library, the headers its public headers reach, and the package files.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(wb_coupling_client PROPERTIES EXPORT_NAME client)
target_include_directories(wb_coupling_client PUBLIC
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/wavebroker/client>)
install(TARGETS wb_coupling_client EXPORT wavebrokerTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES coupling_client.hpp wavebroker.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wavebroker/client)
install(FILES ${WAVEBROKER_ROOT}/protocol/codec.hpp ${WAVEBROKER_ROOT}/protocol/frame.hpp
  ${WAVEBROKER_ROOT}/protocol/messages.hpp ${WAVEBROKER_ROOT}/protocol/protocol_error.hpp
  ${WAVEBROKER_ROOT}/protocol/rules.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wavebroker/protocol)
set(WAVEBROKER_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/wavebroker)
install(EXPORT wavebrokerTargets NAMESPACE wavebroker:: DESTINATION ${WAVEBROKER_CMAKE_DIR})
configure_package_config_file(${WAVEBROKER_ROOT}/cmake/wavebrokerConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wavebrokerConfig.cmake INSTALL_DESTINATION ${WAVEBROKER_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wavebrokerConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wavebrokerConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/wavebrokerConfigVersion.cmake DESTINATION ${WAVEBROKER_CMAKE_DIR})
