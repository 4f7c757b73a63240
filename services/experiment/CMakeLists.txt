# arl_experiment: Table I end to end in one process (no DDS, no files, no threads).
add_library(arl_experiment STATIC experiment.cc iteration_diagnostics.cc)
target_include_directories(arl_experiment PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_experiment PUBLIC arl_policy_search arl_reward_model arl_sim)
arl_warnings(arl_experiment)
