# DDS Security tests (issue 11): real services with their own PKI (made in each test's temp dir
# by deploy/security/make-pki.sh), an intruder participant, and a loopback capture.
set(ARL_BIN ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
add_executable(intruder intruder.cc)
target_link_libraries(intruder PRIVATE arl_dds CLI11::CLI11)
arl_warnings(intruder)
foreach(test secure_run intruders forged_permissions validation capture web_keys secure_demo)
  add_test(NAME security.${test}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${test}.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR})
  set_tests_properties(security.${test} PROPERTIES LABELS "security;integration" TIMEOUT 300)
endforeach()
