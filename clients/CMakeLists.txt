# Clients: the programmed expert (a library, shared by `arl experiment` and, later, arl-expert)
# and the `arl` front end.
add_library(arl_expert STATIC expert/programmed_expert.cc)
target_include_directories(arl_expert PUBLIC ${PROJECT_SOURCE_DIR})
arl_warnings(arl_expert)

add_library(arl_frontend STATIC arl/experiment_command.cc arl/run_command.cc
            arl/store_commands.cc arl/scene_command.cc arl/scene_svg.cc
            arl/diagnostics_plot.cc)
target_include_directories(arl_frontend PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_frontend PUBLIC arl_config arl_expert arl_report arl_service
                      arl_store PRIVATE Threads::Threads)
arl_warnings(arl_frontend)

add_executable(arl arl/main.cc)
target_link_libraries(arl PRIVATE arl_frontend CLI11::CLI11)
arl_warnings(arl)
# `arl run` starts the service executables that sit next to it.
add_dependencies(arl arl-reward arl-policy arl-sim-worker arl-expert)
# `arl run --secure` makes its PKI with the script, found next to the binaries as arl-make-pki.
configure_file(${PROJECT_SOURCE_DIR}/deploy/security/make-pki.sh
               ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/arl-make-pki COPYONLY)

# The DDS side of an expert: what every rating client (programmed, terminal, web) shares.
add_library(arl_expert_client STATIC expert/expert_client.cc)
target_include_directories(arl_expert_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_expert_client PUBLIC arl_service arl_expert)
arl_warnings(arl_expert_client)

add_library(arl_rating_desk STATIC expert/rating_desk.cc)
target_include_directories(arl_rating_desk PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_rating_desk PUBLIC arl_dds)
arl_warnings(arl_rating_desk)

# The scene of a query, from its task config through the registry: what the rating clients draw.
add_library(arl_query_scene STATIC expert/query_scene.cc)
target_include_directories(arl_query_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_query_scene PUBLIC arl_dds arl_config)
arl_warnings(arl_query_scene)

# The rating page: its files are embedded in the binary by a header generated at build time.
set(ARL_WEB_ASSETS index.html app.js style.css)
set(ARL_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/expert/web/assets)
set(ARL_WEB_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/clients/expert/web/web_assets.h)
list(TRANSFORM ARL_WEB_ASSETS PREPEND ${ARL_WEB_DIR}/ OUTPUT_VARIABLE ARL_WEB_ASSET_PATHS)
string(REPLACE ";" "\\;" ARL_WEB_ASSET_LIST "${ARL_WEB_ASSETS}")
add_custom_command(
  OUTPUT ${ARL_WEB_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ARL_WEB_HEADER} -DDIR=${ARL_WEB_DIR}
          "-DFILES=${ARL_WEB_ASSET_LIST}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expert/web/embed_assets.cmake
  DEPENDS ${ARL_WEB_ASSET_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/expert/web/embed_assets.cmake
  COMMENT "Embedding the rating page")
add_library(arl_web_expert STATIC expert/web/web_server.cc expert/web/query_view.cc
                                  expert/web/access_token.cc
                                  ${ARL_WEB_HEADER})
target_include_directories(arl_web_expert PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(arl_web_expert PUBLIC arl_rating_desk arl_query_scene nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::HTTPLIB Threads::Threads)
arl_warnings(arl_web_expert)

add_library(arl_tty_expert STATIC expert/tty/tty_expert.cc expert/tty/terminal_drawing.cc)
target_include_directories(arl_tty_expert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_tty_expert PUBLIC arl_rating_desk arl_query_scene)
arl_warnings(arl_tty_expert)

add_executable(arl-expert expert/expert_main.cc)
target_link_libraries(arl-expert PRIVATE arl_expert_client arl_web_expert arl_tty_expert)
arl_warnings(arl-expert)
