# The algorithm libraries (no DDS, no files, no threads) and, later, their service shells.
add_subdirectory(reward_model)
add_subdirectory(policy_search)
add_subdirectory(experiment)

# arl_config: protobuf text-format configs -> the libraries' option structs and tasks.
add_library(arl_config STATIC common/config.cc)
target_include_directories(arl_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_config PUBLIC arl_proto arl_experiment arl_sim)
arl_warnings(arl_config)

# arl_dds: DDS participant, QoS presets and typed endpoints (the service shells' plumbing).
add_library(arl_dds STATIC common/dds/participant.cc common/dds/qos.cc common/convert.cc
            common/shutdown.cc)
target_include_directories(arl_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_dds PUBLIC arl_idl arl_sim fastrtps)
arl_warnings(arl_dds)
