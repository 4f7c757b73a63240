# The grasp task: its physics, its config and its kind (registered in sim/task_registry.cc).
add_library(arl_task_grasp STATIC grasp_task.cc grasp_scene.cc grasp_config.cc grasp_report.cc grasp_kind.cc)
target_link_libraries(arl_task_grasp PUBLIC arl_task_kind nlohmann_json::nlohmann_json PRIVATE PkgConfig::ODE)
arl_warnings(arl_task_grasp)
set_property(GLOBAL APPEND PROPERTY ARL_TASK_LIBRARIES arl_task_grasp)
