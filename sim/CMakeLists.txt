# arl_sim: DMPs and the tasks (ODE five-link arm, via points, grasping, throwing); arl-sim-worker.
add_library(arl_sim STATIC
  dmp.cc
  task.cc
  five_link_task.cc
  ode_world.cc
  grasp_task.cc
  via_point_task.cc
  throw/throw_task.cc)
target_include_directories(arl_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_sim PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ODE)
arl_warnings(arl_sim)

# The rollout worker's DDS shell, shared by arl-sim-worker and arl-hw-bridge (hardware/).
add_library(arl_worker STATIC worker/rollout_worker.cc)
target_link_libraries(arl_worker PUBLIC arl_service)
arl_warnings(arl_worker)

add_executable(arl-sim-worker worker/worker_main.cc)
target_link_libraries(arl-sim-worker PRIVATE arl_worker)
arl_warnings(arl-sim-worker)
