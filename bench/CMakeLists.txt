# Micro-benchmarks (Google Benchmark) and the scikit-learn comparison driver. See README.md.
add_executable(gp_bench gp_bench.cc)
target_link_libraries(gp_bench PRIVATE arl_reward_model benchmark::benchmark_main)
arl_warnings(gp_bench)

add_executable(reps_bench reps_bench.cc)
target_link_libraries(reps_bench PRIVATE arl_policy_search benchmark::benchmark_main)
arl_warnings(reps_bench)

add_executable(five_link_bench five_link_bench.cc)
target_link_libraries(five_link_bench PRIVATE arl_tasks benchmark::benchmark_main)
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
target_link_libraries(grasp_labels PRIVATE arl_tasks)
arl_warnings(grasp_labels)

# The hardware bridge's added latency per rollout (run bench/hw_bridge_latency.sh).
add_executable(hw_bridge_latency hw_bridge_latency.cc)
target_link_libraries(hw_bridge_latency PRIVATE arl_bridge)
arl_warnings(hw_bridge_latency)

# bench_smoke: every bench once on a tiny setting (bench/smoke.sh), and once with its commands
# broken, which must fail it loudly; so a bench that breaks is caught the day it breaks.
if(ARL_BUILD_TESTS)
  set(ARL_SMOKE bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh ${CMAKE_BINARY_DIR})
  set(ARL_BENCH ${CMAKE_CURRENT_SOURCE_DIR})
  set(ARL_TINY "ARL_BENCH_SET=total_rollouts: 20")
  function(arl_bench_smoke name pattern)
    add_test(NAME bench_smoke.${name} COMMAND ${ARL_SMOKE} ${pattern} ${ARGN})
    set_tests_properties(bench_smoke.${name} PROPERTIES LABELS bench_smoke TIMEOUT 300
                         ENVIRONMENT "${ARL_TINY}")
  endfunction()
  arl_bench_smoke(dds_overhead "speed-up over 1 worker [0-9.]+$"
                  -- bash ${ARL_BENCH}/dds_overhead.sh @BIN@ ${PROJECT_SOURCE_DIR}/configs/five_link_pi.txtpb 1)
  arl_bench_smoke(store_cost "ratio of medians: [0-9.]+"
                  -- bash ${ARL_BENCH}/store_cost.sh @BIN@ 1 2)
  arl_bench_smoke(security_overhead "dispatch, secure: \\{"
                  -- bash ${ARL_BENCH}/security_overhead.sh @BIN@ ${PROJECT_SOURCE_DIR}/configs/five_link_pi.txtpb 1 20)
  arl_bench_smoke(secure_start "^secure_start: 1 runs .*: 0 failed"
                  -- bash ${ARL_BENCH}/secure_start.sh @BIN@ 1 --intruders --no-load)
  arl_bench_smoke(waiting_cost "^waiting_cost: arl-reward [0-9.]+ % of a core"
                  -- bash ${ARL_BENCH}/waiting_cost.sh @BIN@ 10 2)
  arl_bench_smoke(shared_workers "all 3 results equal their in-process runs"
                  -- bash ${ARL_BENCH}/shared_workers.sh @BIN@ 3 2)
  arl_bench_smoke(soak "^soak: [0-9]+ runs in [0-9]+ s, every result equal"
                  -- bash ${ARL_BENCH}/soak.sh @BIN@ 0.01 @OUT@ 5)
  arl_bench_smoke(audit_cost "^all: [0-9.]+ median [0-9.]+ s"
                  -- bash ${ARL_BENCH}/audit_cost.sh @BIN@ 1)
  arl_bench_smoke(heldout "Median of the per-variant query medians"
                  -- bash ${ARL_BENCH}/heldout.sh @BIN@ @OUT@ 1 1)
  arl_bench_smoke(paper_experiments "^\\| five_link_pi \\|"
                  -- bash ${ARL_BENCH}/paper_experiments.sh @BIN@ @OUT@ 1)
  arl_bench_smoke(web_latency "\"visible_median_ms\""
                  -- bash ${ARL_BENCH}/web_latency.sh @BIN@ 5)
  # The added latency is a difference of two medians: within the noise it can come out negative.
  arl_bench_smoke(hw_bridge_latency "added -?[0-9.]+ ms per rollout \\(outcomes identical\\)"
                  -- bash ${ARL_BENCH}/hw_bridge_latency.sh @BIN@ 5)
  arl_bench_smoke(run_gp_compare "1 start from theta"
                  -- bash ${ARL_BENCH}/run_gp_compare.sh @BIN@ --sizes 30 --seeds 1 --repeats 1)
  set_property(TEST bench_smoke.run_gp_compare APPEND PROPERTY
               ENVIRONMENT "ARL_BENCH_VENV=${CMAKE_BINARY_DIR}/bench-venv")
  arl_bench_smoke(gp_bench "BM_GpLmlGradient/n:50"
                  -- @BIN@/gp_bench --benchmark_filter=BM_GpLmlGradient/n:50$ --benchmark_min_time=0.01)
  arl_bench_smoke(reps_bench "BM_RepsUpdateDiag/N:30"
                  -- @BIN@/reps_bench --benchmark_filter=BM_RepsUpdateDiag/N:30$ --benchmark_min_time=0.01)
  arl_bench_smoke(five_link_bench "BM_FiveLinkRollout"
                  -- @BIN@/five_link_bench --benchmark_min_time=0.01)
  arl_bench_smoke(dds_dispatch_bench "dispatch_minus_simulation"
                  -- @BIN@/dds_dispatch_bench 20)
  arl_bench_smoke(ack_latency "median"
                  -- @BIN@/ack_latency 20)
  arl_bench_smoke(grasp_labels "upright"
                  -- @BIN@/grasp_labels 10)
  # Its executables run in containers: broken through the config instead (a field that does not
  # exist, which the policy container refuses).
  add_test(NAME bench_smoke.compose_scale
           COMMAND ${ARL_SMOKE} "median wall: 1 worker" --break-env "ARL_BENCH_SET=bench_smoke_broken: 1"
                   -- bash ${ARL_BENCH}/compose_scale.sh ${CMAKE_BINARY_DIR} 1 2)
  set_tests_properties(bench_smoke.compose_scale PROPERTIES LABELS "bench_smoke;compose" TIMEOUT 600
                       FIXTURES_REQUIRED arl_image ENVIRONMENT "ARL_BENCH_SET=total_rollouts: 40")
endif()

# Nothing moves unless on purpose: every shipped config, short (20 rollouts), against the list of
# bench/expected/shipped_tiny.txt (the full-length list, bench/expected/shipped_1seed.txt, is
# checked by running bench/results_digest.sh by hand: about 15 minutes here).
if(ARL_BUILD_TESTS)
  add_test(NAME results.shipped_unchanged
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/results_digest.sh ${CMAKE_BINARY_DIR} check
                   ${CMAKE_CURRENT_SOURCE_DIR}/expected/shipped_tiny.txt)
  set_tests_properties(results.shipped_unchanged PROPERTIES LABELS results TIMEOUT 600
                       ENVIRONMENT "ARL_BENCH_SET=total_rollouts: 20")
endif()
