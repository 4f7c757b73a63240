// Dispatch cost per rollout next to a raw Fast DDS round trip of messages of the same size,
// measured in the same run. Two processes each time:
//   raw:      this process writes a RolloutRequest (100 omega values) on a plain topic; an echo
//             child answers each with a RolloutResult (5 outcome values, 50-frame trajectory).
//   dispatch: the policy service's Dispatcher sends one-at-a-time (in_flight 1) via-point
//             episodes to a real arl-sim-worker; request -> result minus the worker's own
//             simulation time is the dispatch cost.
// Usage: dds_dispatch_bench [ROUNDS [PKI]]   (prints a JSON object; PKI: a make-pki.sh
// directory with policy/ and worker-1/, to measure both under DDS Security)
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_args.h"
#include "services/common/convert.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "services/common/shutdown.h"
#include "services/policy_search/service/dispatcher.h"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
constexpr const char* kPing = "bench/ping";
constexpr const char* kPong = "bench/pong";

arl::dds::RolloutResult resultLike(const arl::dds::RolloutRequest& q) {
  arl::dds::RolloutResult r;
  r.experiment_id(q.experiment_id());
  r.episode_id(q.episode_id());
  r.outcome(std::vector<double>(5, 0.25));
  arl::Trajectory t;
  t.joint_angles = Eigen::MatrixXd::Constant(50, 5, 0.1);
  t.end_effector = Eigen::MatrixXd::Constant(50, 2, 0.2);
  r.trajectory(arl::toWire(t));
  return r;
}

// With DDS Security (a make-pki.sh directory with policy/ and worker-1/), the raw round trip runs
// on the rollout topics, which those identities are granted; the echo is the worker.
std::string pingTopic(const std::string& pki) {
  return pki.empty() ? kPing : arl::topics::kRolloutRequest;
}
std::string pongTopic(const std::string& pki) {
  return pki.empty() ? kPong : arl::topics::kRolloutResult;
}
std::string identity(const std::string& pki, const char* role) {
  return pki.empty() ? "" : pki + "/" + role;
}

int echo(int domain, const std::string& pki) {
  arl::installShutdownHandlers();
  arl::dds::Participant p(domain, "bench-echo", identity(pki, "worker-1"));
  arl::dds::Reader<arl::dds::RolloutRequest> in(p, pingTopic(pki), arl::dds::TopicClass::kWork);
  arl::dds::Writer<arl::dds::RolloutResult> out(p, pongTopic(pki), arl::dds::TopicClass::kWork);
  arl::dds::DataWaiter waiter;
  waiter.attach(in.raw());
  while (!arl::shutdownRequested()) {
    waiter.wait(100ms);
    for (const auto& s : in.take()) {
      if (s.valid()) out.write(resultLike(s.data));
    }
  }
  return 0;
}

pid_t spawn(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot start " + args[0]);
  }
  return pid;
}

void stop(pid_t pid) {
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
}

struct Stats {
  double median_us, p99_us, mean_us;
};

Stats stats(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  double sum = 0;
  for (double x : us) sum += x;
  return {us[us.size() / 2], us[std::min(us.size() - 1, us.size() * 99 / 100)],
          sum / static_cast<double>(us.size())};
}

std::string json(const char* name, const Stats& s) {
  return std::string("\"") + name + "\": {\"median_us\": " + std::to_string(s.median_us) +
         ", \"p99_us\": " + std::to_string(s.p99_us) +
         ", \"mean_us\": " + std::to_string(s.mean_us) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  const int domain = 180 + static_cast<int>(getpid() % 40);
  if (argc > 1 && std::strcmp(argv[1], "--echo") == 0) {
    if (argc < 3) return 2;
    return echo(static_cast<int>(
                    arl::bench::wholeNumber("dds_dispatch_bench", "--echo DOMAIN", argv[2], 0)),
                argc > 3 ? argv[3] : "");
  }
  const int rounds =
      argc > 1
          ? static_cast<int>(arl::bench::wholeNumber("dds_dispatch_bench", "ROUNDS", argv[1], 1))
          : 1000;
  const std::string pki = argc > 2 ? std::filesystem::absolute(argv[2]).string() : "";
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string bin = std::filesystem::path(self).parent_path().string();

  // Raw round trip.
  std::vector<double> raw;
  int resent = 0;
  {
    const pid_t child = spawn({self, "--echo", std::to_string(domain), pki});
    arl::dds::Participant p(domain, "bench-ping", identity(pki, "policy"));
    arl::dds::Writer<arl::dds::RolloutRequest> out(p, pingTopic(pki), arl::dds::TopicClass::kWork);
    arl::dds::Reader<arl::dds::RolloutResult> in(p, pongTopic(pki), arl::dds::TopicClass::kWork);
    if (!out.waitForReaders(1, 20s) || !in.waitForWriters(1, 20s)) {
      stop(child);
      std::cerr << "dds_dispatch_bench: the echo process did not match within 20 s\n";
      return 1;
    }
    arl::dds::DataWaiter waiter;
    waiter.attach(in.raw());
    arl::dds::RolloutRequest q;
    q.experiment_id("bench");
    q.worker_id("echo");
    q.omega(std::vector<double>(100, 0.5));
    for (int i = 0; i < rounds + 50; ++i) {
      q.episode_id(static_cast<std::uint64_t>(i));
      const auto t0 = Clock::now();
      out.write(q);
      bool got = false;
      int sends = 1;
      auto sent = t0;
      while (!got) {
        waiter.wait(100ms);
        for (const auto& s : in.take())
          got = got || (s.valid() && s.data.episode_id() == q.episode_id());
        if (got || Clock::now() - sent < 1s) continue;
        // The echo's writer may match our reader after its reader matched our writer: a reply
        // sent before that is lost (volatile), so a round without a reply is sent again (and
        // not timed), and one that never gets a reply ends the bench instead of hanging it.
        if (++sends > 20) {
          stop(child);
          std::cerr << "dds_dispatch_bench: no reply to round " << i << " in 20 s\n";
          return 1;
        }
        out.write(q);
        sent = Clock::now();
        ++resent;
      }
      if (i >= 50 && sends == 1)
        raw.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
    stop(child);
  }

  // Dispatch through the policy service's Dispatcher to a real worker.
  std::vector<double> dispatch;
  double simulation_us = 0.0;
  {
    std::vector<std::string> worker_args = {bin + "/arl-sim-worker", "--domain",
                                            std::to_string(domain), "--worker-id", "bench-worker"};
    if (!pki.empty()) worker_args.insert(worker_args.end(), {"--security", pki + "/worker-1"});
    const pid_t worker = spawn(worker_args);
    arl::dds::Participant p(domain, "bench-dispatch", identity(pki, "policy"));
    arl::DispatchOptions options;
    options.in_flight = 1;
    arl::Dispatcher d(p, "bench", "via_point {}", options);
    d.waitForWorkers(1, 20s);
    std::this_thread::sleep_for(700ms);  // past the join grace
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < rounds + 50; ++i) {
      arl::Episode e;
      e.id = static_cast<std::uint64_t>(i);
      e.omega = Eigen::VectorXd(20);
      for (int k = 0; k < 20; ++k) e.omega[k] = n(rng);
      const auto t0 = Clock::now();
      const auto results = d.run({e});
      const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      const double sim = results.at(e.id).simulation_seconds() * 1e6;
      if (i >= 50) {
        dispatch.push_back(us - sim);
        simulation_us += sim;
      }
    }
    stop(worker);
  }
  const Stats r = stats(raw), s = stats(dispatch);
  std::cout << "{" << json("raw_round_trip", r) << ", " << json("dispatch_minus_simulation", s)
            << ", \"ratio_median\": " << s.median_us / r.median_us
            << ", \"mean_simulation_us\": " << simulation_us / rounds << ", \"rounds\": " << rounds
            << ", \"secure\": " << (pki.empty() ? "false" : "true")
            << ", \"raw_rounds_resent\": " << resent << "}\n";
  return 0;
}
