# The hardware bridge (DESIGN §6, docs/HARDWARE.md): the wire (length-prefixed protobuf frames
# on TCP), the limits check, the robot client; arl-hw-bridge (a rollout worker) and the
# reference robot-side adapter arl-sim-robot (drives the ODE model).
add_library(arl_bridge STATIC bridge/frame_socket.cc bridge/joint_limits.cc
            bridge/robot_client.cc)
target_include_directories(arl_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_bridge PUBLIC arl_config)
arl_warnings(arl_bridge)

add_executable(arl-hw-bridge bridge/bridge_main.cc)
target_link_libraries(arl-hw-bridge PRIVATE arl_bridge arl_worker)
arl_warnings(arl-hw-bridge)

add_executable(arl-sim-robot sim_robot/sim_robot_main.cc)
target_link_libraries(arl-sim-robot PRIVATE arl_bridge CLI11::CLI11 Threads::Threads)
arl_warnings(arl-sim-robot)
