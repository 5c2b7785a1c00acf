# bench: speed is measured here, not in tests. Results: docs/results/benchmarks.md (scripts/bench.sh).
add_executable(bench_step_latency step_latency.cpp)
target_link_libraries(bench_step_latency PRIVATE wb_server wb_sph_client)

add_executable(bench_codec codec_bench.cpp)
target_link_libraries(bench_codec PRIVATE wb_protocol benchmark::benchmark)

add_executable(bench_cell_list cell_list_bench.cpp)
target_link_libraries(bench_cell_list PRIVATE wb_sph benchmark::benchmark)

add_executable(bench_dambreak dambreak_bench.cpp)
target_link_libraries(bench_dambreak PRIVATE wb_sph)

add_executable(bench_fnpf fnpf_bench.cpp)
target_link_libraries(bench_fnpf PRIVATE wb_wave_sources)

add_executable(bench_pair_loop pair_loop_bench.cpp)
target_link_libraries(bench_pair_loop PRIVATE wb_sph)

# The soak's session (bench/soak.py): a paced coupled session that resumes when the broker is lost.
add_executable(soak_client soak_client.cpp)
target_link_libraries(soak_client PRIVATE wavebroker::client)
