#include "hardware/bridge/robot_client.h"

#include <iostream>
#include <thread>

#include "services/wiring/config.h"
#include "sim/task_registry.h"

namespace arl::hw {

RobotClient::RobotClient(RobotClientOptions options) : options_(std::move(options)) {
  if (options_.port <= 0 || options_.port > 65535) {
    throw std::invalid_argument("robot port must be in 1..65535");
  }
}

void RobotClient::connectOnce() {
  std::lock_guard<std::mutex> lock(send_);
  socket_ = FrameSocket::connect(options_.host, options_.port, options_.connect_timeout);
  pb::BridgeFrame hello;
  hello.mutable_hello()->set_protocol_version(1);
  hello.mutable_hello()->set_bridge_id(options_.bridge_id);
  const auto deadline = Clock::now() + options_.connect_timeout;
  socket_.send(hello, deadline);
  const pb::BridgeFrame reply = socket_.receive(deadline);
  if (!reply.has_robot_info()) {
    socket_.close();
    throw BridgeError(BridgeError::Kind::kProtocol,
                      "the robot did not answer Hello with RobotInfo");
  }
  if (reply.robot_info().protocol_version() != 1) {
    socket_.close();
    throw BridgeError(BridgeError::Kind::kProtocol,
                      "the robot speaks protocol version " +
                          std::to_string(reply.robot_info().protocol_version()) + ", the bridge 1");
  }
  limits_ = limitsFrom(reply.robot_info());
  info_ = reply.robot_info();
}

void RobotClient::connect() {
  std::chrono::milliseconds wait = options_.backoff;
  for (int attempt = 1;; ++attempt) {
    try {
      connectOnce();
      return;
    } catch (const BridgeError& e) {
      if (e.kind() == BridgeError::Kind::kProtocol || attempt >= options_.reconnect_attempts) {
        throw;
      }
      std::cerr << "[arl-hw-bridge] " << e.what() << "; retrying in " << wait.count() << " ms\n";
    }
    std::this_thread::sleep_for(wait);
    wait = std::min(wait * 2, options_.backoff_max);
  }
}

void RobotClient::reconnect() {
  {
    std::lock_guard<std::mutex> lock(send_);
    socket_.close();
  }
  ++reconnections_;
  connect();
}

void RobotClient::sendStop(const std::string& reason) {
  std::lock_guard<std::mutex> lock(send_);
  if (!socket_.open()) return;
  pb::BridgeFrame stop;
  stop.mutable_stop()->set_reason(reason);
  try {
    socket_.send(stop, Clock::now() + std::chrono::milliseconds(200));
  } catch (const BridgeError&) {
    // The connection is gone: the robot side stops on a lost connection (docs/HARDWARE.md).
  }
}

void RobotClient::emergencyStop(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(stop_reason_mutex_);
    if (stopped_) return;
    stop_reason_ = reason;
  }
  stopped_ = true;
  std::cerr << "[arl-hw-bridge] EMERGENCY STOP: " << reason << "\n";
  sendStop("emergency stop: " + reason);
}

Rollout RobotClient::runOnce(const pb::BridgeFrame& request, std::uint64_t episode_id) {
  moving_ = true;
  struct Idle {
    std::atomic<bool>& m;
    ~Idle() { m = false; }
  } idle{moving_};
  {
    std::lock_guard<std::mutex> lock(send_);
    socket_.send(request, Clock::now() + options_.step_timeout);
  }
  auto deadline = Clock::now() + options_.step_timeout;
  for (;;) {
    // Short slices, so that an emergency stop is acted on at once.
    if (!socket_.readable(std::chrono::milliseconds(20))) {
      if (stopped_)
        throw RolloutRefused("emergency stop during episode " + std::to_string(episode_id));
      if (Clock::now() > deadline) {
        sendStop("step timeout");
        throw BridgeError(BridgeError::Kind::kTimeout,
                          "the robot reported nothing for " +
                              std::to_string(options_.step_timeout.count()) +
                              " ms during episode " + std::to_string(episode_id));
      }
      continue;
    }
    const pb::BridgeFrame frame = socket_.receive(deadline);
    if (frame.has_progress()) {
      deadline = Clock::now() + options_.step_timeout;
      continue;
    }
    if (!frame.has_outcome()) {
      throw BridgeError(BridgeError::Kind::kProtocol,
                        "unexpected frame while moving (expected Progress or MeasuredOutcome)");
    }
    const pb::MeasuredOutcome& m = frame.outcome();
    if (m.episode_id() != episode_id) {
      throw BridgeError(BridgeError::Kind::kProtocol,
                        "the robot answered episode " + std::to_string(m.episode_id()) + " while " +
                            std::to_string(episode_id) + " was running");
    }
    if (!m.error().empty()) throw RolloutRefused("robot: " + m.error());
    Rollout r;
    r.outcome = Eigen::Map<const Eigen::VectorXd>(m.outcome().data(), m.outcome_size());
    const int frames = static_cast<int>(m.measured_frames());
    const int joints = static_cast<int>(request.trajectory().joints());
    r.trajectory.duration = m.duration();
    if (frames > 0 && m.measured_positions_size() == frames * joints &&
        m.display_points_size() == frames * 2) {
      r.trajectory.joint_angles.resize(frames, joints);
      r.trajectory.end_effector.resize(frames, 2);
      for (int f = 0; f < frames; ++f) {
        for (int j = 0; j < joints; ++j) {
          r.trajectory.joint_angles(f, j) = m.measured_positions(f * joints + j);
        }
        r.trajectory.end_effector(f, 0) = m.display_points(2 * f);
        r.trajectory.end_effector(f, 1) = m.display_points(2 * f + 1);
      }
    }
    return r;
  }
}

Rollout RobotClient::execute(const std::string& task_config, const Eigen::VectorXd& omega,
                             const Eigen::VectorXd& context, std::uint64_t seed,
                             std::uint64_t episode_id) {
  std::lock_guard<std::mutex> one_at_a_time(rollout_);
  if (stopped_) {
    std::lock_guard<std::mutex> lock(stop_reason_mutex_);
    throw RolloutRefused("emergency stop is in force (" + stop_reason_ + "): episode " +
                         std::to_string(episode_id) + " refused");
  }
  pb::BridgeFrame request;
  pb::JointTrajectory* t = request.mutable_trajectory();
  try {
    const pb::TaskConfig task = parseTaskConfig(task_config);
    *t = taskKind(task).desiredTrajectory(task, omega);
  } catch (const std::exception& e) {
    throw RolloutRefused(std::string("no trajectory for the robot: ") + e.what());
  }
  if (!socket_.open()) connect();
  if (const auto why = checkTrajectory(*t, limits_)) {
    throw RolloutRefused("refused before moving, episode " + std::to_string(episode_id) + ": " +
                         *why);
  }
  t->set_episode_id(episode_id);
  t->set_task_config(task_config);
  for (Eigen::Index i = 0; i < omega.size(); ++i) t->add_omega(omega[i]);
  for (Eigen::Index i = 0; i < context.size(); ++i) t->add_context(context[i]);
  t->set_seed(seed);
  for (int attempt = 0;; ++attempt) {
    try {
      if (!socket_.open()) reconnect();
      return runOnce(request, episode_id);
    } catch (const BridgeError& e) {
      if (e.kind() == BridgeError::Kind::kProtocol || attempt >= options_.retries || stopped_) {
        std::lock_guard<std::mutex> lock(send_);
        socket_.close();
        throw;
      }
      std::cerr << "[arl-hw-bridge] episode " << episode_id << ": " << e.what()
                << "; reconnecting and re-executing\n";
      ++retried_;
      std::lock_guard<std::mutex> lock(send_);
      socket_.close();
    }
  }
}

}  // namespace arl::hw
