# Compose tests: the experiment across Docker containers (deploy/docker-compose.yml). compose.image
# builds the image from this build (and the base image when missing: nothing is pulled) and is
# the fixture the others require, so `ctest` on a clean machine builds it first.
set(ARL_BIN ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
add_test(NAME compose.image
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/image.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR})
set_tests_properties(compose.image PROPERTIES LABELS compose TIMEOUT 900 FIXTURES_SETUP arl_image
                                              RUN_SERIAL TRUE)
foreach(test equivalence worker_kill expert_disconnect scale reward_restart crash_restart expert_web
             secure)
  add_test(NAME compose.${test}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${test}.sh ${ARL_BIN} ${PROJECT_SOURCE_DIR})
  set_tests_properties(compose.${test} PROPERTIES LABELS compose TIMEOUT 300
                                                  FIXTURES_REQUIRED arl_image RUN_SERIAL TRUE)
endforeach()
