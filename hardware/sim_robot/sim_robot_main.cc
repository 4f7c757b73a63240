// arl-sim-robot: the reference robot-side adapter of the hardware bridge (docs/HARDWARE.md).
// A separate process that speaks the bridge protocol on TCP and drives the ODE model of the
// task it is sent, so that arl-hw-bridge is tested end to end as a real robot would be. It
// runs the task's own tracking controller on omega (the same DMP the bridge streamed), so its
// outcomes are bit-identical to arl-sim-worker's. Faults for tests: a connection dropped
// mid-rollout, a stalled step (the robot stops reporting), tight declared limits.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include <CLI/CLI.hpp>

#include "hardware/bridge/frame_socket.h"
#include "services/wiring/config.h"

namespace {

using namespace std::chrono_literals;
using arl::hw::BridgeError;
using arl::hw::Clock;
using arl::hw::FrameSocket;

std::atomic<bool> quit{false};
extern "C" void onSignal(int) { quit = true; }

struct Faults {
  std::set<std::uint64_t> drop;   // close the connection mid-rollout (first time only)
  std::set<std::uint64_t> stall;  // never report (first time only)
};

struct Robot {
  std::string id = "sim-robot";
  int joints = 5;
  double position_max = 100.0, velocity_max = 1000.0, acceleration_max = 1e7;
  Faults faults;
  std::map<std::string, std::unique_ptr<arl::Task>> tasks;
  int executed = 0;
};

void send(FrameSocket& s, const arl::pb::BridgeFrame& f) { s.send(f, Clock::now() + 2s); }

arl::pb::BridgeFrame failure(std::uint64_t episode, const std::string& why) {
  arl::pb::BridgeFrame f;
  f.mutable_outcome()->set_episode_id(episode);
  f.mutable_outcome()->set_error(why);
  return f;
}

// Serves one bridge connection until it closes.
void serve(FrameSocket& s, Robot& robot) {
  while (!quit) {
    if (!s.readable(100ms)) continue;
    const arl::pb::BridgeFrame in = s.receive(Clock::now() + 2s);
    if (in.has_hello()) {
      arl::pb::BridgeFrame out;
      arl::pb::RobotInfo* info = out.mutable_robot_info();
      info->set_protocol_version(1);
      info->set_robot_id(robot.id);
      info->set_joints(static_cast<std::uint32_t>(robot.joints));
      for (int j = 0; j < robot.joints; ++j) {
        info->add_position_min(-robot.position_max);
        info->add_position_max(robot.position_max);
        info->add_velocity_max(robot.velocity_max);
        info->add_acceleration_max(robot.acceleration_max);
      }
      info->add_tasks("five_link");
      info->add_tasks("grasp");
      send(s, out);
      continue;
    }
    if (in.has_stop()) continue;  // nothing is moving
    if (!in.has_trajectory()) {
      send(s, failure(0, "unexpected frame: expected Hello, JointTrajectory or StopCommand"));
      continue;
    }
    const arl::pb::JointTrajectory& t = in.trajectory();
    const std::uint64_t episode = t.episode_id();
    if (static_cast<int>(t.joints()) != robot.joints) {
      send(s, failure(episode, "this robot has " + std::to_string(robot.joints) + " joints"));
      continue;
    }
    if (robot.faults.stall.erase(episode)) {
      std::cerr << "[arl-sim-robot] fault: stalling episode " << episode << "\n";
      continue;  // reports nothing; the bridge's step timeout must fire
    }
    arl::pb::BridgeFrame progress;
    progress.mutable_progress()->set_episode_id(episode);
    progress.mutable_progress()->set_step(0);
    progress.mutable_progress()->set_steps(static_cast<std::uint32_t>(t.positions_size()) /
                                           std::max(1u, t.joints()));
    send(s, progress);
    if (robot.faults.drop.erase(episode)) {
      std::cerr << "[arl-sim-robot] fault: dropping the connection in episode " << episode << "\n";
      s.close();
      return;
    }
    try {
      auto it = robot.tasks.find(t.task_config());
      if (it == robot.tasks.end()) {
        it = robot.tasks
                 .emplace(t.task_config(), arl::makeTask(arl::parseTaskConfig(t.task_config())))
                 .first;
      }
      const Eigen::VectorXd omega =
          Eigen::Map<const Eigen::VectorXd>(t.omega().data(), t.omega_size());
      const Eigen::VectorXd context =
          Eigen::Map<const Eigen::VectorXd>(t.context().data(), t.context_size());
      // The model runs on its own thread; meanwhile the adapter reports progress and watches
      // for a stop (a real controller would abort the motion).
      auto run = std::async(std::launch::async,
                            [&] { return it->second->execute(omega, context, t.seed()); });
      bool stopped = false;
      std::uint32_t tick = 0;
      while (run.wait_for(50ms) != std::future_status::ready) {
        progress.mutable_progress()->set_step(++tick);
        send(s, progress);
        if (s.readable(0ms)) {
          const arl::pb::BridgeFrame f = s.receive(Clock::now() + 2s);
          if (f.has_stop()) stopped = true;
        }
      }
      const arl::Rollout r = run.get();
      if (stopped) {
        send(s, failure(episode, "stopped on the bridge's command"));
        continue;
      }
      arl::pb::BridgeFrame out;
      arl::pb::MeasuredOutcome* m = out.mutable_outcome();
      m->set_episode_id(episode);
      for (Eigen::Index i = 0; i < r.outcome.size(); ++i) m->add_outcome(r.outcome[i]);
      const auto& q = r.trajectory.joint_angles;
      const auto& p = r.trajectory.end_effector;
      m->set_measured_frames(static_cast<std::uint32_t>(q.rows()));
      m->set_duration(r.trajectory.duration);
      for (Eigen::Index f = 0; f < q.rows(); ++f) {
        for (Eigen::Index j = 0; j < q.cols(); ++j) m->add_measured_positions(q(f, j));
        m->add_display_points(p(f, 0));
        m->add_display_points(p(f, 1));
      }
      send(s, out);
      ++robot.executed;
    } catch (const BridgeError&) {
      throw;
    } catch (const std::exception& e) {
      send(s, failure(episode, e.what()));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arl-sim-robot: reference robot-side adapter for arl-hw-bridge (ODE model)"};
  std::string host = "127.0.0.1", port_file;
  int port = 0;
  Robot robot;
  std::vector<std::uint64_t> drop, stall;
  app.add_option("--host", host, "Listen address (numeric IPv4)")->capture_default_str();
  app.add_option("--port", port, "TCP port (0: any free one, see --port-file)");
  app.add_option("--port-file", port_file, "Write the port listened on to this file");
  app.add_option("--robot-id", robot.id, "Name in RobotInfo")->capture_default_str();
  app.add_option("--joints", robot.joints, "Joints declared")->capture_default_str();
  app.add_option("--position-max", robot.position_max, "|q| limit declared, rad");
  app.add_option("--velocity-max", robot.velocity_max, "|q'| limit declared, rad/s");
  app.add_option("--acceleration-max", robot.acceleration_max, "|q''| limit declared, rad/s^2");
  app.add_option("--drop-at-episode", drop, "Fault: close the connection mid-rollout (once)");
  app.add_option("--stall-at-episode", stall, "Fault: never report this episode (once)");
  CLI11_PARSE(app, argc, argv);
  robot.faults.drop.insert(drop.begin(), drop.end());
  robot.faults.stall.insert(stall.begin(), stall.end());
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);
  try {
    arl::hw::FrameListener listener(host, port);
    if (!port_file.empty()) std::ofstream(port_file) << listener.port() << "\n";
    std::cerr << "[arl-sim-robot] " << robot.id << " listening on " << host << ":"
              << listener.port() << "\n";
    while (!quit) {
      FrameSocket s = listener.accept(200ms);
      if (!s.open()) continue;
      try {
        serve(s, robot);
      } catch (const BridgeError& e) {
        std::cerr << "[arl-sim-robot] connection ended: " << e.what() << "\n";
      }
    }
    std::cerr << "[arl-sim-robot] executed " << robot.executed << " rollouts\n";
  } catch (const std::exception& e) {
    std::cerr << "arl-sim-robot: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
