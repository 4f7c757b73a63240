# arl_sim: what every task stands on: DMPs, the ODE world, the Task interface and its default scene.
add_library(arl_sim STATIC dmp.cc task.cc ode_world.cc planar_arm.cc)
target_include_directories(arl_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_sim PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ODE)
arl_warnings(arl_sim)

# arl_task_kind: what a task folder registers (task_kind.h).
add_library(arl_task_kind STATIC task_kind.cc)
target_link_libraries(arl_task_kind PUBLIC arl_sim arl_proto arl_experiment)
arl_warnings(arl_task_kind)

# One folder per task (docs/ADDING_A_TASK.md): each builds its library and appends it to
# ARL_TASK_LIBRARIES; task_registry.cc lists their kinds.
file(GLOB task_folders CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(folder ${task_folders})
  get_filename_component(folder ${folder} DIRECTORY)
  add_subdirectory(${folder})
endforeach()
get_property(task_libraries GLOBAL PROPERTY ARL_TASK_LIBRARIES)

# arl_tasks: the registry, the one place that names every task.
add_library(arl_tasks STATIC task_registry.cc)
target_link_libraries(arl_tasks PUBLIC arl_task_kind ${task_libraries})
arl_warnings(arl_tasks)

# The rollout worker's DDS shell, shared by arl-sim-worker and arl-hw-bridge (hardware/).
add_library(arl_worker STATIC worker/rollout_worker.cc)
target_link_libraries(arl_worker PUBLIC arl_service)
arl_warnings(arl_worker)

add_executable(arl-sim-worker worker/worker_main.cc)
target_link_libraries(arl-sim-worker PRIVATE arl_worker)
arl_warnings(arl-sim-worker)
