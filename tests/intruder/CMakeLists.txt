# The intruder of issue 11 (intruder.cc) and the attack tests that replay it against the
# services without DDS Security: real processes on a loopback domain.
add_executable(arl-intruder intruder.cc)
target_link_libraries(arl-intruder PRIVATE arl_config arl_dds CLI11::CLI11
                      nlohmann_json::nlohmann_json)
arl_warnings(arl-intruder)

set(ARL_BIN ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
foreach(test fake_results phantom_worker answer_queries fake_rewards)
  add_test(NAME intruder.${test}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${test}.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR})
  set_tests_properties(intruder.${test} PROPERTIES LABELS integration TIMEOUT 300)
endforeach()
