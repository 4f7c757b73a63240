# Integration tests: the real executables as separate processes over Fast DDS on this machine.
include(GoogleTest)
set(ARL_BIN ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
foreach(test equivalence worker_failure isolation crash_resume status_waits export_replay
             network_faults hw_bridge hw_demo transfer scene_plot diagnostics_plot
             status_asking late_peers orphans person_suspend live_id)
  add_test(NAME integration.${test}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${test}.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR})
  set_tests_properties(integration.${test} PROPERTIES LABELS integration TIMEOUT 300)
endforeach()

add_executable(reward_service_test reward_service_test.cc)
target_link_libraries(reward_service_test PRIVATE arl_dds GTest::gtest_main)
target_compile_definitions(reward_service_test PRIVATE ARL_BIN_DIR="${ARL_BIN}")
arl_warnings(reward_service_test)
add_dependencies(reward_service_test arl-reward)
gtest_discover_tests(reward_service_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120)

add_executable(qos_profiles_test qos_profiles_test.cc)
target_link_libraries(qos_profiles_test PRIVATE arl_dds GTest::gtest_main)
target_compile_definitions(qos_profiles_test PRIVATE ARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
arl_warnings(qos_profiles_test)
gtest_discover_tests(qos_profiles_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)

add_executable(dds_plumbing_test dds_plumbing_test.cc)
target_link_libraries(dds_plumbing_test PRIVATE arl_dds GTest::gtest_main)
arl_warnings(dds_plumbing_test)
gtest_discover_tests(dds_plumbing_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 60)

add_executable(emergency_stop_test emergency_stop_test.cc)
target_link_libraries(emergency_stop_test PRIVATE arl_dds GTest::gtest_main)
arl_warnings(emergency_stop_test)
gtest_discover_tests(emergency_stop_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 60)

add_executable(expert_client_test expert_client_test.cc)
target_link_libraries(expert_client_test PRIVATE arl_expert_client GTest::gtest_main)
arl_warnings(expert_client_test)
gtest_discover_tests(expert_client_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 60)

add_executable(rating_desk_test rating_desk_test.cc)
target_link_libraries(rating_desk_test PRIVATE arl_rating_desk GTest::gtest_main)
arl_warnings(rating_desk_test)
gtest_discover_tests(rating_desk_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 60)

add_executable(reward_store_test reward_store_test.cc)
target_link_libraries(reward_store_test PRIVATE arl_dds arl_store GTest::gtest_main)
target_compile_definitions(reward_store_test PRIVATE ARL_BIN_DIR="${ARL_BIN}")
arl_warnings(reward_store_test)
add_dependencies(reward_store_test arl-reward)
gtest_discover_tests(reward_store_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120)

add_executable(bad_worker_test bad_worker_test.cc)
target_link_libraries(bad_worker_test PRIVATE arl_dds GTest::gtest_main)
target_compile_definitions(bad_worker_test PRIVATE ARL_BIN_DIR="${ARL_BIN}"
                           ARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
arl_warnings(bad_worker_test)
add_dependencies(bad_worker_test arl arl-reward arl-policy arl-sim-worker arl-expert)
gtest_discover_tests(bad_worker_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120)
# A person rating through the web page, played by headless Chromium; screenshots of every step
# are kept in the build tree.
add_test(NAME integration.web_expert
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_expert.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_expert_screens)
set_tests_properties(integration.web_expert PROPERTIES LABELS integration TIMEOUT 300)
add_test(NAME integration.tty_expert
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tty_expert.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/tty_expert_panes)
set_tests_properties(integration.tty_expert PROPERTIES LABELS integration TIMEOUT 300)
# Claims in the terminal (tmux, three clients): the second expert is shown the other query, the
# third is told who is looking at the one it is shown.
add_test(NAME integration.tty_claims
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tty_claims.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/tty_claims_panes)
set_tests_properties(integration.tty_claims PROPERTIES LABELS integration TIMEOUT 300)
# Demonstration on request in the terminal (tmux): d, d N, refusals, the record unchanged.
add_test(NAME integration.tty_demo
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tty_demo.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/tty_demo_panes)
set_tests_properties(integration.tty_demo PROPERTIES LABELS integration TIMEOUT 300)
add_test(NAME integration.run_expert
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_expert.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/run_expert_screens)
set_tests_properties(integration.run_expert PROPERTIES LABELS integration TIMEOUT 300)
add_test(NAME integration.web_token
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_token.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_token_screens)
set_tests_properties(integration.web_token PROPERTIES LABELS integration TIMEOUT 300)
add_test(NAME integration.web_two_experts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_two_experts.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_two_experts_screens)
set_tests_properties(integration.web_two_experts PROPERTIES LABELS integration TIMEOUT 300)
# The page draws the grasping task (issue 12.8): the hand, the box, the fingertip forces.
add_test(NAME integration.web_grasp
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_grasp.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_grasp_screens)
set_tests_properties(integration.web_grasp PROPERTIES LABELS integration TIMEOUT 300)
# The page draws the throwing task from its generic scene: the arm, the ball's flight, the basket.
add_test(NAME integration.web_throw
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_throw.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_throw_screens)
set_tests_properties(integration.web_throw PROPERTIES LABELS integration TIMEOUT 300)
add_test(NAME integration.web_claims
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_claims.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_claims_screens)
set_tests_properties(integration.web_claims PROPERTIES LABELS integration TIMEOUT 300)

# Amend / undo against a real arl-reward on a store (restart included).
add_executable(reward_amend_test reward_amend_test.cc)
target_link_libraries(reward_amend_test PRIVATE arl_dds arl_store GTest::gtest_main)
target_compile_definitions(reward_amend_test PRIVATE ARL_BIN_DIR="${ARL_BIN}")
arl_warnings(reward_amend_test)
add_dependencies(reward_amend_test arl-reward)
gtest_discover_tests(reward_amend_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 120)
# Amend and undo through the page (headless Chromium), the store's record and `arl replay`.
add_test(NAME integration.web_amend
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_amend.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_amend_screens)
set_tests_properties(integration.web_amend PROPERTIES LABELS integration TIMEOUT 300)
# Demonstration on request through the page (headless Chromium): frames bit for bit, the limit,
# and the summary unchanged by demonstrations.
add_test(NAME integration.web_demo
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_demo.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_demo_screens)
set_tests_properties(integration.web_demo PROPERTIES LABELS integration TIMEOUT 400)

add_executable(rollout_worker_test rollout_worker_test.cc)
target_link_libraries(rollout_worker_test PRIVATE arl_worker GTest::gtest_main)
arl_warnings(rollout_worker_test)
gtest_discover_tests(rollout_worker_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 60)
