# Micro-benchmarks (Google Benchmark) and the scikit-learn comparison driver. See README.md.
add_executable(gp_bench gp_bench.cc)
target_link_libraries(gp_bench PRIVATE arl_reward_model benchmark::benchmark_main)
arl_warnings(gp_bench)

add_executable(reps_bench reps_bench.cc)
target_link_libraries(reps_bench PRIVATE arl_policy_search benchmark::benchmark_main)
arl_warnings(reps_bench)

add_executable(five_link_bench five_link_bench.cc)
target_link_libraries(five_link_bench PRIVATE arl_sim benchmark::benchmark_main)
arl_warnings(five_link_bench)

# Reads the CSVs written by sklearn_gp_compare.py; run both with run_gp_compare.sh.
add_executable(gp_compare gp_compare.cc)
target_link_libraries(gp_compare PRIVATE arl_reward_model)
arl_warnings(gp_compare)

# Dispatch cost per rollout vs a raw Fast DDS round trip (starts arl-sim-worker).
add_executable(dds_dispatch_bench dds_dispatch_bench.cc)
target_link_libraries(dds_dispatch_bench PRIVATE arl_policy_service)
arl_warnings(dds_dispatch_bench)
add_dependencies(dds_dispatch_bench arl-sim-worker)

# Submit -> ack latency of a rating with the store's commit in it (starts arl-reward).
add_executable(ack_latency ack_latency.cc)
target_link_libraries(ack_latency PRIVATE arl_dds)
target_compile_definitions(ack_latency PRIVATE ARL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
arl_warnings(ack_latency)
add_dependencies(ack_latency arl-reward)
# The grasping task's label mix under random parameters and the 5-NN separability of the forces.
add_executable(grasp_labels grasp_labels.cc)
target_link_libraries(grasp_labels PRIVATE arl_sim)
arl_warnings(grasp_labels)

# The hardware bridge's added latency per rollout (run bench/hw_bridge_latency.sh).
add_executable(hw_bridge_latency hw_bridge_latency.cc)
target_link_libraries(hw_bridge_latency PRIVATE arl_bridge)
arl_warnings(hw_bridge_latency)
