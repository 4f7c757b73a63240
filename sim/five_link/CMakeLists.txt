# The five-link task: its physics, its config and its kind (registered in sim/task_registry.cc).
add_library(arl_task_five_link STATIC five_link_task.cc five_link_scene.cc five_link_kind.cc)
target_link_libraries(arl_task_five_link PUBLIC arl_task_kind PRIVATE PkgConfig::ODE)
arl_warnings(arl_task_five_link)
set_property(GLOBAL APPEND PROPERTY ARL_TASK_LIBRARIES arl_task_five_link)
