# The via-point task: its physics, its config and its kind (registered in sim/task_registry.cc).
add_library(arl_task_via_point STATIC via_point_task.cc via_point_scene.cc via_point_kind.cc)
target_link_libraries(arl_task_via_point PUBLIC arl_task_kind PRIVATE PkgConfig::ODE)
arl_warnings(arl_task_via_point)
set_property(GLOBAL APPEND PROPERTY ARL_TASK_LIBRARIES arl_task_via_point)
