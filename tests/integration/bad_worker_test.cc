// A worker that returns bad outcomes (the wrong dimension, then NaN), over real DDS: this test is
// that worker, next to a real arl-sim-worker, arl-reward, arl-expert and arl-policy. Its episodes
// run again on the good worker, it is quarantined after two bad results,
// its final ExperimentStatus (what `arl status` prints) lists it, and the experiment ends with the
// in-process result.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"

extern char** environ;

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// summary.json without wall_seconds.
std::string summaryOf(const std::string& dir) {
  std::istringstream in(slurp(dir + "/summary.json"));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("wall_seconds") == std::string::npos) out += line + "\n";
  }
  return out;
}

TEST(BadWorkerTest, BadOutcomesRunAgainElsewhereAndTheWorkerIsQuarantined) {
  const int domain = 20 + static_cast<int>((getpid() + 91) % 200);
  const std::string bin = ARL_BIN_DIR;
  const std::string cfg = ARL_SOURCE_DIR "/configs/via1_budget10.txtpb";
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("arl-bad-worker-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string ref = (dir / "ref").string(), out = (dir / "run").string();
  ASSERT_EQ(
      std::system((bin + "/arl experiment " + cfg + " --no-progress --out " + ref + " > /dev/null")
                      .c_str()),
      0);

  const std::string E = "bad-worker-test", d = std::to_string(domain);
  std::vector<pid_t> pids;
  pids.push_back(spawn({bin + "/arl-reward", "--domain", d, "--experiment", E, cfg},
                       (dir / "reward.log").string()));
  pids.push_back(spawn({bin + "/arl-expert", "programmed", "--domain", d, "--experiment", E, cfg},
                       (dir / "expert.log").string()));
  pids.push_back(
      spawn({bin + "/arl-sim-worker", "--domain", d, "--worker-id", E + "-good", "--experiment", E},
            (dir / "good.log").string()));

  // The bad worker: announces itself, answers every request addressed to it badly.
  dds::Participant p(domain, "bad-worker");
  dds::Writer<arl::dds::WorkerStatus> status(p, topics::kWorkerStatus, dds::TopicClass::kWorker);
  dds::Reader<arl::dds::RolloutRequest> requests(p, topics::kRolloutRequest,
                                                 dds::TopicClass::kWork);
  dds::Writer<arl::dds::RolloutResult> results(p, topics::kRolloutResult, dds::TopicClass::kWork);
  arl::dds::WorkerStatus me;
  me.worker_id(E + "-bad");
  me.experiment_id(E);
  me.capacity(1);
  status.write(me);

  const pid_t policy = spawn({bin + "/arl-policy", "--domain", d, "--experiment", E, cfg, "--out",
                              out, "--min-workers", "2", "--no-progress", "--no-store"},
                             (dir / "policy.log").string());
  // What `arl status` shows: the experiment's status names the quarantined workers.
  dds::Reader<arl::dds::ExperimentStatus> statuses(p, topics::kExperimentStatus,
                                                   dds::TopicClass::kState);
  arl::dds::ExperimentStatus last_status;
  int answered = 0;
  auto last_announce = Clock::now();
  int code = -1;
  const auto deadline = Clock::now() + 90s;
  while (Clock::now() < deadline) {
    int st = 0;
    if (waitpid(policy, &st, WNOHANG) == policy) {
      code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      break;
    }
    if (Clock::now() - last_announce > 400ms) {
      status.write(me);
      last_announce = Clock::now();
    }
    requests.wait(20ms);
    for (const auto& r : requests.take()) {
      if (!r.valid() || r.data.worker_id() != me.worker_id()) continue;
      arl::dds::RolloutResult bad;
      bad.experiment_id(r.data.experiment_id());
      bad.episode_id(r.data.episode_id());
      bad.worker_id(me.worker_id());
      bad.iteration(r.data.iteration());
      // The via-point task's outcome has 1 value: first 3 values, then a NaN.
      bad.outcome(answered == 0 ? std::vector<double>{1.0, 2.0, 3.0}
                                : std::vector<double>{std::nan("")});
      results.write(bad);
      ++answered;
    }
    for (const auto& s : statuses.take()) {
      if (s.valid() && s.data.experiment_id() == E) last_status = s.data;
    }
  }
  for (const auto& s : statuses.take()) {
    if (s.valid() && s.data.experiment_id() == E) last_status = s.data;
  }
  for (pid_t pid : pids) kill(pid, SIGTERM);
  for (pid_t pid : pids) waitpid(pid, nullptr, 0);
  const std::string log = slurp((dir / "policy.log").string());
  ASSERT_EQ(code, 0) << log;
  // Two bad results quarantine it; at most in_flight (2) more requests were already on their way.
  EXPECT_GE(answered, 2);
  EXPECT_LE(answered, 4) << "the quarantined worker got more work\n" << log;
  EXPECT_NE(log.find("returned for episode"), std::string::npos) << log;
  EXPECT_NE(log.find("3 outcome values (the task has 1)"), std::string::npos) << log;
  EXPECT_NE(log.find("a non-finite outcome"), std::string::npos) << log;
  EXPECT_NE(log.find("worker " + E + "-bad quarantined after 2 bad results"), std::string::npos)
      << log;
  EXPECT_TRUE(last_status.finished());
  EXPECT_EQ(last_status.quarantined_workers(), std::vector<std::string>{E + "-bad"});
  EXPECT_EQ(summaryOf(out), summaryOf(ref));
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace arl
