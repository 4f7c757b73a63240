# libFuzzer targets (ARL_FUZZ=ON, clang only; see fuzz/run.sh). Everything in this build is
# compiled with -fsanitize=fuzzer-no-link,address,undefined; the targets link libFuzzer.
foreach(target config_fuzz store_fuzz dds_messages_fuzz)
  add_executable(${target} ${target}.cc)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  arl_warnings(${target})
endforeach()
target_link_libraries(config_fuzz PRIVATE arl_config)
target_link_libraries(store_fuzz PRIVATE arl_store)
target_link_libraries(dds_messages_fuzz PRIVATE arl_store arl_checks)
