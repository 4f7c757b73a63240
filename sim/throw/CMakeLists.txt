# The throwing task: its physics, its config and its kind (registered in sim/task_registry.cc).
add_library(arl_task_throw STATIC throw_task.cc throw_kind.cc)
target_link_libraries(arl_task_throw PUBLIC arl_task_kind PRIVATE PkgConfig::ODE)
arl_warnings(arl_task_throw)
set_property(GLOBAL APPEND PROPERTY ARL_TASK_LIBRARIES arl_task_throw)
