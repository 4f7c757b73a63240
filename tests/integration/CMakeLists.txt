# Integration tests: the real executables as separate processes over Fast DDS on this machine.
include(GoogleTest)
set(ARL_BIN ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
foreach(test equivalence worker_failure isolation hw_bridge transfer)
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

add_executable(expert_client_test expert_client_test.cc)
target_link_libraries(expert_client_test PRIVATE arl_expert_client GTest::gtest_main)
arl_warnings(expert_client_test)
gtest_discover_tests(expert_client_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 60)
