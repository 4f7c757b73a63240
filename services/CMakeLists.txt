# The algorithm libraries (no DDS, no files, no threads) and, later, their service shells.
add_subdirectory(reward_model)
add_subdirectory(policy_search)
add_subdirectory(experiment)

# The wiring (services/wiring): above the tasks and the algorithms, below the service shells.
# arl_config: protobuf text-format configs -> the libraries' option structs and tasks.
add_library(arl_config STATIC wiring/config.cc wiring/prior_ratings.cc)
target_include_directories(arl_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_config PUBLIC arl_proto arl_experiment arl_tasks
                      PRIVATE nlohmann_json::nlohmann_json)
arl_warnings(arl_config)

# arl_dds: DDS participant, QoS presets and typed endpoints (the service shells' plumbing).
add_library(arl_dds STATIC common/dds/participant.cc common/dds/qos.cc
            common/dds/worker_filter.cc common/dds/interfaces.cc common/dds/emergency_stop.cc
            common/dds/security.cc common/dds/experiment_role.cc
            common/convert.cc
            common/shutdown.cc common/repeated_line.cc)
target_include_directories(arl_dds PUBLIC ${PROJECT_SOURCE_DIR})
find_package(OpenSSL REQUIRED)
target_link_libraries(arl_dds PUBLIC arl_idl arl_sim fastrtps PRIVATE OpenSSL::Crypto)
arl_warnings(arl_dds)

# arl_checks: what services check of each incoming DDS message before using it (pure
# functions over the IDL types; the services and fuzz/dds_messages_fuzz run the same code).
add_library(arl_checks STATIC common/message_checks.cc reward_model/service/rating_verdict.cc)
target_include_directories(arl_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_checks PUBLIC arl_idl)
arl_warnings(arl_checks)
target_link_libraries(arl_dds PUBLIC arl_checks)

# arl_report: experiment directories (CSV, summary.json, SVG curves).
add_library(arl_report STATIC wiring/report.cc wiring/svg_plot.cc)
target_include_directories(arl_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_report PUBLIC arl_config nlohmann_json::nlohmann_json)
arl_warnings(arl_report)

# arl_store: the experiment store (SQLite; services/store/experiment_store.h).
find_package(SQLite3 REQUIRED)
add_library(arl_store STATIC store/sqlite.cc store/experiment_store.cc)
target_include_directories(arl_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_store PUBLIC arl_proto SQLite::SQLite3)
# Conversions between DDS types and stored records (used by the services' journals).
target_sources(arl_store PRIVATE common/record_convert.cc)
target_link_libraries(arl_store PUBLIC arl_idl)
arl_warnings(arl_store)

# arl_service_options: the command line every service shares (services/common, the ground floor).
add_library(arl_service_options STATIC common/service_options.cc)
target_include_directories(arl_service_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_service_options PUBLIC arl_dds arl_proto CLI11::CLI11)
arl_warnings(arl_service_options)
target_link_libraries(arl_config PUBLIC arl_service_options)

# arl_service: what every service shell shares (command line, config loading, reports).
add_library(arl_service INTERFACE)
target_link_libraries(arl_service INTERFACE arl_config arl_dds arl_report arl_service_options)

# The reward service's rating bookkeeping: plain C++, unit-tested without DDS.
add_library(arl_rating_book STATIC reward_model/service/rating_book.cc)
target_include_directories(arl_rating_book PUBLIC ${PROJECT_SOURCE_DIR})
arl_warnings(arl_rating_book)

# The reward service's journal (the store's replay on resume) and its per-sender budget: libraries
# of their own so that unit tests link them (tests/unit/reward_journal_test.cc, sender_budget_test.cc).
add_library(arl_reward_journal STATIC reward_model/service/reward_journal.cc)
target_link_libraries(arl_reward_journal PUBLIC arl_store)
arl_warnings(arl_reward_journal)
add_library(arl_sender_budget STATIC reward_model/service/sender_budget.cc)
target_include_directories(arl_sender_budget PUBLIC ${PROJECT_SOURCE_DIR})
arl_warnings(arl_sender_budget)

add_executable(arl-reward reward_model/service/reward_service.cc reward_model/service/reward_main.cc)
target_link_libraries(arl-reward PRIVATE arl_service arl_store arl_rating_book arl_reward_journal
                      arl_sender_budget)
arl_warnings(arl-reward)

add_library(arl_policy_service STATIC policy_search/service/dispatcher.cc
            policy_search/service/policy_service.cc policy_search/service/policy_journal.cc
            policy_search/service/demonstration_gate.cc)
target_link_libraries(arl_policy_service PUBLIC arl_service arl_store)
arl_warnings(arl_policy_service)
add_executable(arl-policy policy_search/service/policy_main.cc)
target_link_libraries(arl-policy PRIVATE arl_policy_service)
arl_warnings(arl-policy)
