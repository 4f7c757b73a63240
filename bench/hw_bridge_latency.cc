// The hardware bridge's added latency per rollout: the same five-link rollouts executed in
// process (Task::execute) and through RobotClient -> TCP loopback -> arl-sim-robot (which runs
// the same Task::execute). Run with bench/hw_bridge_latency.sh, which starts the robot.
//   hw_bridge_latency PORT [rollouts=100]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "bench/bench_args.h"
#include "hardware/bridge/robot_client.h"
#include "services/wiring/config.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: hw_bridge_latency PORT [rollouts]\n");
    return 2;
  }
  const int n =
      argc > 2
          ? static_cast<int>(arl::bench::wholeNumber("hw_bridge_latency", "rollouts", argv[2], 1))
          : 100;
  arl::hw::RobotClientOptions o;
  o.port = static_cast<int>(arl::bench::wholeNumber("hw_bridge_latency", "PORT", argv[1], 1));
  arl::hw::RobotClient client(o);
  client.connect();
  arl::pb::TaskConfig config;
  config.mutable_five_link();
  const std::string text = arl::taskConfigText(config);
  const std::unique_ptr<arl::Task> task = arl::makeTask(config);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.5);
  double direct = 0.0, bridged = 0.0;
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd w(task->parameterDim());
    for (Eigen::Index k = 0; k < w.size(); ++k) w[k] = normal(rng);
    auto t0 = Clock::now();
    const arl::Rollout a = task->execute(w, Eigen::VectorXd(0), 0);
    direct += std::chrono::duration<double>(Clock::now() - t0).count();
    t0 = Clock::now();
    const arl::Rollout b = client.execute(text, w, Eigen::VectorXd(0), 0, static_cast<unsigned>(i));
    bridged += std::chrono::duration<double>(Clock::now() - t0).count();
    if (a.outcome != b.outcome) {
      std::fprintf(stderr, "rollout %d: the bridged outcome differs\n", i);
      return 1;
    }
  }
  std::printf(
      "five_link, %d rollouts: in process %.2f ms, through the bridge %.2f ms, "
      "added %.2f ms per rollout (outcomes identical)\n",
      n, 1e3 * direct / n, 1e3 * bridged / n, 1e3 * (bridged - direct) / n);
  return 0;
}
