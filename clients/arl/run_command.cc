#include "clients/arl/run_command.h"

#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include "services/common/config.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "services/common/service_options.h"
#include "services/common/shutdown.h"
#include "services/experiment/experiment.h"

extern char** environ;

namespace arl {
namespace {

using namespace std::chrono_literals;

std::string binaryDir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
}

// A child process, terminated (SIGTERM, then SIGKILL) if still running when it goes.
class Child {
 public:
  Child(const std::string& name, const std::vector<std::string>& args) : name_(name) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
      throw std::runtime_error("cannot start " + args[0]);
    }
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // True once exited; `code` gets its exit status.
  bool exited(int* code) {
    if (pid_ <= 0) {
      *code = code_;
      return true;
    }
    int status = 0;
    rusage usage{};
    if (wait4(pid_, &status, WNOHANG, &usage) == pid_) {
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      cpu_seconds_ = seconds(usage.ru_utime) + seconds(usage.ru_stime);
      pid_ = -1;
      *code = code_;
      return true;
    }
    return false;
  }
  void terminate() {
    if (pid_ > 0) kill(pid_, SIGTERM);
  }
  void stop() {
    int code = 0;
    if (exited(&code)) return;
    terminate();
    for (int i = 0; i < 1000 && !exited(&code); ++i) std::this_thread::sleep_for(5ms);
    if (!exited(&code)) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  const std::string& name() const { return name_; }
  // CPU time (user + system) of the process, once it has exited.
  double cpuSeconds() const { return cpu_seconds_; }

 private:
  static double seconds(const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  }
  std::string name_;
  pid_t pid_ = -1;
  int code_ = 0;
  double cpu_seconds_ = 0.0;
};

}  // namespace

int runRunCommand(const RunCommand& command) {
  const pb::ExperimentConfig config = loadConfig(command.config, command.sets);
  if (command.workers < 1) throw ConfigError("--workers must be >= 1");
  if (command.expert != "programmed" && command.expert != "web" && command.expert != "tty" &&
      command.expert != "none") {
    throw ConfigError("--expert '" + command.expert + "': use web, tty, programmed or none");
  }
  const std::string experiment = command.experiment.empty()
                                     ? config.name() + "-" + std::to_string(getpid())
                                     : command.experiment;
  validateExperimentId(experiment);
  installShutdownHandlers();
  const std::string bin = binaryDir();
  std::vector<std::string> common = {"--domain", std::to_string(command.domain), "--experiment",
                                     experiment};
  if (!command.config.empty()) common.push_back(command.config);
  for (const std::string& s : command.sets) {
    common.push_back("--set");
    common.push_back(s);
  }
  auto with = [&](std::vector<std::string> head, const std::vector<std::string>& tail) {
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  };

  std::vector<std::unique_ptr<Child>> services;
  services.push_back(std::make_unique<Child>("arl-reward", with({bin + "/arl-reward"}, common)));
  for (int i = 0; i < command.workers; ++i) {
    const std::string id = experiment + "-w" + std::to_string(i + 1);
    const std::vector<std::string> args = {
        bin + "/arl-sim-worker", "--domain", std::to_string(command.domain), "--worker-id", id,
        "--experiment",          experiment};
    services.push_back(std::make_unique<Child>(id, args));
  }
  const std::vector<std::string> person = {"--domain", std::to_string(command.domain),
                                           "--experiment", experiment};
  std::vector<std::string> person_id;
  if (!command.expert_id.empty()) person_id = {"--expert-id", command.expert_id};
  if (command.expert == "programmed") {
    services.push_back(std::make_unique<Child>(
        "arl-expert",
        with({bin + "/arl-expert", "programmed", "--expert-id", kProgrammedExpertId}, common)));
  } else if (command.expert == "web") {
    // arl-expert prints the page's URL; the run waits for the person's ratings.
    services.push_back(std::make_unique<Child>(
        "arl-expert",
        with(with({bin + "/arl-expert", "web", "--listen", command.listen}, person), person_id)));
    std::cerr << "[arl] experiment " << experiment
              << ": the learner waits for your ratings on the page (Ctrl-C stops)\n";
  } else if (command.expert == "tty") {
    services.push_back(std::make_unique<Child>(
        "arl-expert", with(with({bin + "/arl-expert", "tty"}, person), person_id)));
  } else {  // none
    std::cerr << "[arl] experiment " << experiment << " waits for an expert on DDS domain "
              << command.domain << ", e.g.: arl-expert web --domain " << command.domain
              << " --experiment " << experiment << "\n";
  }
  std::vector<std::string> policy_args = with(
      {bin + "/arl-policy", "--out", command.out, "--min-workers", std::to_string(command.workers)},
      common);
  // The terminal belongs to the person rating in it: the policy's progress line would garble it.
  if (!command.progress || command.expert == "tty") policy_args.push_back("--no-progress");
  Child policy("arl-policy", policy_args);

  int code = 0;
  std::set<std::string> gone;  // services already reported as exited
  while (!policy.exited(&code)) {
    if (shutdownRequested()) {
      std::cerr << "\n[arl] interrupted: stopping the experiment\n";
      policy.stop();
      for (auto& s : services) s->stop();
      return 130;
    }
    for (auto& s : services) {
      int c = 0;
      if (!s->exited(&c) || !gone.insert(s->name()).second) continue;
      std::cerr << "[arl] " << s->name() << " exited early ("
                << (c > 128 ? "signal " + std::to_string(c - 128) : "code " + std::to_string(c))
                << ")";
      if (s->name() == "arl-reward" || s->name() == "arl-expert") {
        std::cerr << "; stopping\n";
        policy.stop();
        return 2;
      }
      std::cerr << "; its rollouts go to the other workers\n";
    }
    std::this_thread::sleep_for(5ms);
  }
  for (auto& s : services) s->terminate();
  for (auto& s : services) s->stop();
  // Where the CPU went: on a machine with few cores the services compete with the workers.
  std::cerr << "[arl] CPU seconds: " << policy.name() << " " << std::fixed << std::setprecision(2)
            << policy.cpuSeconds();
  for (const auto& s : services) std::cerr << ", " << s->name() << " " << s->cpuSeconds();
  std::cerr << "\n";
  return code;
}

int runStatusCommand(int domain, double wait_seconds) {
  dds::Participant participant(domain, "arl-status");
  dds::Reader<arl::dds::ExperimentStatus> experiments(participant, topics::kExperimentStatus,
                                                      dds::TopicClass::kState);
  dds::Reader<arl::dds::ModelStatus> models(participant, topics::kModelStatus,
                                            dds::TopicClass::kState);
  dds::Reader<arl::dds::WorkerStatus> workers(participant, topics::kWorkerStatus,
                                              dds::TopicClass::kWorker);
  std::map<std::string, arl::dds::ExperimentStatus> e;
  std::map<std::string, arl::dds::ModelStatus> m;
  std::map<std::string, arl::dds::WorkerStatus> w;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(wait_seconds * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    for (const auto& s : experiments.take()) {
      if (s.valid()) e[s.data.experiment_id()] = s.data;
    }
    for (const auto& s : models.take()) {
      if (s.valid()) m[s.data.experiment_id()] = s.data;
    }
    for (const auto& s : workers.take()) {
      if (s.valid()) w[s.data.worker_id()] = s.data;
    }
    std::this_thread::sleep_for(50ms);
  }
  std::cout << "domain " << domain << ": " << e.size() << " experiment(s), " << w.size()
            << " worker(s)\n";
  for (const auto& [id, s] : e) {
    std::cout << "experiment " << id << " (" << s.task() << ")"
              << (s.finished() ? " finished" : " running") << ": iteration " << s.iteration()
              << ", rollouts " << s.rollouts() << "/" << s.total_rollouts() << ", queries "
              << s.queries() << ", mean predicted reward " << std::fixed << std::setprecision(1)
              << s.mean_predicted_reward() << ", workers " << s.workers().size() << "\n";
    const auto it = m.find(id);
    if (it != m.end()) {
      std::cout << "  reward model: " << it->second.ratings() << " ratings, "
                << it->second.candidates() << " candidates, " << it->second.pending_queries()
                << " pending queries, noise std " << it->second.noise_std() << "\n";
    }
  }
  for (const auto& [id, s] : w) {
    std::cout << "worker " << id << " serving "
              << (s.experiment_id().empty() ? std::string("any experiment") : s.experiment_id())
              << ", outstanding " << s.outstanding() << "\n";
  }
  return 0;
}

}  // namespace arl
