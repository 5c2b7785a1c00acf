# Links only the installed package (tests/install/check_installed_client.sh builds it).
cmake_minimum_required(VERSION 3.16)
project(cpp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(wavebroker 0.2 REQUIRED)
add_executable(cpp_consumer main.cpp)
target_link_libraries(cpp_consumer PRIVATE wavebroker::client)
