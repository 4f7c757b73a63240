# Network-namespace tests: hosts made of Linux network namespaces on this machine (root needed).
set(ARL_BIN ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
foreach(test local_only experiment profiles)
  add_test(NAME netns.${test}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${test}.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR})
  set_tests_properties(netns.${test} PROPERTIES LABELS netns TIMEOUT 300)
endforeach()
