// arl-hw-bridge: a rollout worker (WORKER_HARDWARE) that executes on a robot controller over
// the bridge protocol (docs/HARDWARE.md) instead of in ODE. It shares arl-sim-worker's DDS
// shell (sim/worker/rollout_worker.h): the same announcement, dispatch and results. One bridge
// process drives one robot over one connection; rollouts are serialised on it. SIGINT/SIGTERM
// stop the robot at once (emergency stop) before the bridge exits.
#include <unistd.h>

#include <atomic>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "hardware/bridge/robot_client.h"
#include "services/common/convert.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/security.h"
#include "services/common/dds/topics.h"
#include "services/common/service_options.h"
#include "services/common/shutdown.h"
#include "sim/worker/rollout_worker.h"

int main(int argc, char** argv) {
  CLI::App app{"arl-hw-bridge: rollout worker that executes on a robot over TCP"};
  int domain = 0;
  std::string worker_id, experiment, security, robot = "127.0.0.1:7420";
  int step_timeout_ms = 2000, connect_timeout_ms = 2000, retries = 2;
  app.add_option("--robot", robot, "Robot controller HOST:PORT")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--worker-id", worker_id, "Unique worker name (default: hw-<host>-<pid>)");
  app.add_option("--experiment", experiment, "Serve only this experiment (default: any)");
  app.add_option("--step-timeout-ms", step_timeout_ms, "Longest silence of a moving robot")
      ->capture_default_str();
  app.add_option("--connect-timeout-ms", connect_timeout_ms, "Per connection attempt")
      ->capture_default_str();
  app.add_option("--retries", retries, "Re-executions after a dropped connection or a stall")
      ->capture_default_str();
  arl::addSecurityOption(app, security);
  app.footer("Honours FASTRTPS_DEFAULT_PROFILES_FILE and ROS_DISCOVERY_SERVER.");
  CLI11_PARSE(app, argc, argv);
  try {
    arl::installShutdownHandlers();
    if (worker_id.empty()) {
      char host[64] = {0};
      gethostname(host, sizeof(host) - 1);
      worker_id = std::string("hw-") + host + "-" + std::to_string(getpid());
    }
    arl::validateExperimentId(worker_id);
    if (!experiment.empty()) arl::validateExperimentId(experiment);
    // Before the robot: a bridge that could not join the domain must not hold the robot.
    if (!security.empty()) arl::dds::checkSecurityFiles(security);
    const auto colon = robot.rfind(':');
    if (colon == std::string::npos) throw std::invalid_argument("--robot must be HOST:PORT");
    arl::hw::RobotClientOptions o;
    o.host = robot.substr(0, colon);
    o.port = std::stoi(robot.substr(colon + 1));
    o.bridge_id = worker_id;
    o.step_timeout = std::chrono::milliseconds(step_timeout_ms);
    o.connect_timeout = std::chrono::milliseconds(connect_timeout_ms);
    o.retries = retries;
    arl::hw::RobotClient client(o);
    client.connect();  // before announcing: a worker without its robot takes no work
    std::cerr << "[arl-hw-bridge] " << worker_id << " connected to robot "
              << client.info().robot_id() << " (" << client.info().joints() << " joints) at "
              << robot << "\n";

    arl::dds::Participant participant(domain, "arl-hw-bridge/" + worker_id, security, 2.0);
    arl::dds::Reader<arl::dds::EmergencyStop> stops(participant, arl::topics::kEmergencyStop,
                                                    arl::dds::TopicClass::kState);
    // A signal or an EmergencyStop sample (from the policy service, an expert client or
    // `arl estop`) stops the robot at once, even in the middle of a rollout.
    std::atomic<bool> done{false};
    std::thread watcher([&] {
      while (!done) {
        if (arl::shutdownRequested()) {
          client.emergencyStop("signal");
          return;
        }
        for (const auto& s : stops.take()) {
          if (!s.valid()) continue;
          if (!s.data.experiment_id().empty() && !experiment.empty() &&
              s.data.experiment_id() != experiment) {
            continue;
          }
          client.emergencyStop(s.data.source() + ": " + s.data.reason());
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });

    std::vector<std::string> tasks(client.info().tasks().begin(), client.info().tasks().end());
    arl::RolloutWorker worker(participant, worker_id, experiment, arl::dds::WORKER_HARDWARE, tasks,
                              [&](const arl::Task&, const arl::dds::RolloutRequest& r) {
                                return client.execute(r.task_config(), arl::fromWire(r.omega()),
                                                      arl::fromWire(r.context_features()), r.seed(),
                                                      r.episode_id());
                              });
    worker.run();
    done = true;
    watcher.join();
    // The worker may notice the signal before the watcher does: stop the robot either way.
    if (arl::shutdownRequested()) client.emergencyStop("signal");
    std::cout << worker_id << ": executed " << worker.executed() << " rollouts, busy "
              << worker.busySeconds() << " s, " << client.retried() << " re-executed, "
              << client.reconnections() << " reconnections\n";
    arl::dds::leaveIfDeletionHangs();  // the robot is stopped: the participant goes next
  } catch (const std::exception& e) {
    std::cerr << "arl-hw-bridge: error: " << e.what() << "\n";
    arl::dds::exitProcess(2);
  }
  arl::dds::exitProcess(0);
}
