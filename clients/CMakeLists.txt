# Clients: the programmed expert (a library, shared by `arl experiment` and, later, arl-expert)
# and the `arl` front end.
add_library(arl_expert STATIC expert/programmed_expert.cc)
target_include_directories(arl_expert PUBLIC ${PROJECT_SOURCE_DIR})
arl_warnings(arl_expert)

add_library(arl_frontend STATIC arl/experiment_command.cc arl/run_command.cc
            arl/store_commands.cc)
target_include_directories(arl_frontend PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_frontend PUBLIC arl_config arl_expert arl_report arl_service
                      arl_store PRIVATE Threads::Threads)
arl_warnings(arl_frontend)

add_executable(arl arl/main.cc)
target_link_libraries(arl PRIVATE arl_frontend CLI11::CLI11)
arl_warnings(arl)
# `arl run` starts the service executables that sit next to it.
add_dependencies(arl arl-reward arl-policy arl-sim-worker arl-expert)

# The DDS side of an expert: what every rating client (programmed, terminal, web) shares.
add_library(arl_expert_client STATIC expert/expert_client.cc)
target_include_directories(arl_expert_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_expert_client PUBLIC arl_service arl_expert)
arl_warnings(arl_expert_client)

add_executable(arl-expert expert/expert_main.cc)
target_link_libraries(arl-expert PRIVATE arl_expert_client)
arl_warnings(arl-expert)
