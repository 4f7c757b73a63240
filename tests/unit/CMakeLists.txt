# GoogleTest unit suites: one executable per concept, each test registered with CTest.
include(GoogleTest)

# arl_unit_test(<name> LIBS <targets...>): builds tests/unit/<name>.cc against the given libraries.
function(arl_unit_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  arl_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

arl_unit_test(reward_model_test LIBS arl_reward_model)
arl_unit_test(acquisition_function_test LIBS arl_reward_model)
arl_unit_test(acquisition_algorithm_test LIBS arl_reward_model)
arl_unit_test(reps_test LIBS arl_policy_search)
arl_unit_test(dmp_test LIBS arl_sim)
arl_unit_test(tasks_test LIBS arl_sim Threads::Threads)
arl_unit_test(messages_test LIBS arl_idl arl_proto)
arl_unit_test(config_test LIBS arl_config)
arl_unit_test(experiment_test LIBS arl_config arl_expert arl_frontend)
arl_unit_test(grasp_task_test LIBS arl_config Threads::Threads)
