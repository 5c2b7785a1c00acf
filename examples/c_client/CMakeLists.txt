# A solver of your own, coupled through the installed client library:
#   cmake --install build --prefix $HOME/wavebroker       (from the wavebroker checkout)
#   cmake -S examples/c_client -B c_client_build -DCMAKE_PREFIX_PATH=$HOME/wavebroker
#   cmake --build c_client_build && c_client_build/c_client --port 50007 --steps 200
cmake_minimum_required(VERSION 3.16)
project(c_client LANGUAGES C)
find_package(wavebroker 0.2 REQUIRED)
add_executable(c_client main.c)
target_link_libraries(c_client PRIVATE wavebroker::client m)
