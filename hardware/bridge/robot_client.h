// One robot controller behind one TCP connection (docs/HARDWARE.md). RobotClient::execute runs
// a rollout: it turns omega into the joint trajectory, checks it against the limits the robot
// declared (refusing with the reason before anything moves), streams it, and waits for the
// measured outcome with a timeout on every step. A dropped connection or a stalled step is
// retried on a fresh connection (reconnect with exponential back-off); an emergency stop ends
// the current rollout and refuses every later one. Rollouts on one robot are serialised.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include "hardware/bridge/frame_socket.h"
#include "hardware/bridge/joint_limits.h"
#include "sim/task.h"

namespace arl::hw {

struct RobotClientOptions {
  std::string host = "127.0.0.1";
  int port = 0;
  std::string bridge_id = "arl-hw-bridge";
  std::chrono::milliseconds connect_timeout{2000};
  std::chrono::milliseconds step_timeout{2000};  // longest silence while the robot moves
  int retries = 2;                               // re-executions after a drop or a stall
  int reconnect_attempts = 6;                    // per reconnection
  std::chrono::milliseconds backoff{100};        // first wait; doubles up to backoff_max
  std::chrono::milliseconds backoff_max{2000};
};

// What went wrong with a rollout, for the RolloutResult's error.
class RolloutRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RobotClient {
 public:
  explicit RobotClient(RobotClientOptions options);

  // Connects (with back-off) and reads the robot's RobotInfo; throws BridgeError.
  void connect();
  // Executes one rollout. Throws RolloutRefused (limits, emergency stop, robot error) or
  // BridgeError once the retries are used up. Thread-safe: concurrent calls queue.
  Rollout execute(const std::string& task_config, const Eigen::VectorXd& omega,
                  const Eigen::VectorXd& context, std::uint64_t seed, std::uint64_t episode_id);
  // From any thread (a signal watcher, a DDS listener): stop the robot now and refuse from
  // then on.
  void emergencyStop(const std::string& reason);
  bool stopped() const { return stopped_; }
  const pb::RobotInfo& info() const { return info_; }
  int reconnections() const { return reconnections_; }
  int retried() const { return retried_; }

 private:
  void connectOnce();
  void reconnect();
  Rollout runOnce(const pb::BridgeFrame& request, std::uint64_t episode_id);
  void sendStop(const std::string& reason);

  RobotClientOptions options_;
  FrameSocket socket_;
  pb::RobotInfo info_;
  JointLimits limits_;
  std::mutex rollout_;  // one rollout on the robot at a time
  std::mutex send_;     // a stop may be sent while a rollout reads
  std::atomic<bool> stopped_{false};
  std::atomic<bool> moving_{false};
  std::string stop_reason_;
  std::mutex stop_reason_mutex_;
  int reconnections_ = 0;
  int retried_ = 0;
};

}  // namespace arl::hw
