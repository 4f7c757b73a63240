#include "clients/arl/run_command.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "services/common/dds/experiment_role.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/security.h"
#include "services/common/dds/topics.h"
#include "services/common/service_options.h"
#include "services/common/shutdown.h"
#include "services/experiment/experiment.h"
#include "services/store/experiment_store.h"
#include "services/wiring/config.h"
#include "sim/task_registry.h"

extern char** environ;

namespace arl {
namespace {

using namespace std::chrono_literals;

std::string binaryDir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
}

// The identity directories of a secure run: made in OUT/pki by arl-make-pki (deploy/security/
// make-pki.sh, copied next to the binaries) unless the operator gave a PKI; each is checked
// here, so that a bad file stops the run before any service starts, with the file named.
std::map<std::string, std::string> securityDirs(const RunCommand& command,
                                                const std::vector<std::string>& roles) {
  std::string root = command.security;
  if (root.empty()) {
    root = command.out + "/pki";
    std::vector<std::string> args = {binaryDir() + "/arl-make-pki", root};
    args.insert(args.end(), roles.begin(), roles.end());
    std::string line;
    for (const std::string& a : args) line += "'" + a + "' ";
    std::filesystem::create_directories(command.out);
    if (std::system((line + ">/dev/null").c_str()) != 0) {
      throw std::runtime_error("--secure: making the PKI failed: " + line);
    }
    std::cerr << "[arl] DDS Security on: identities in " << root << " (CA key in " << root
              << "/ca)\n";
  }
  std::map<std::string, std::string> dirs;
  for (const std::string& role : roles) {
    const std::string dir = root + "/" + role;
    if (!std::filesystem::is_directory(dir)) {
      throw ConfigError("--security " + root + ": no identity '" + role + "' (" + dir +
                        "); make it with arl-make-pki " + root + " " + role);
    }
    dds::checkSecurityFiles(dir);
    dirs[role] = dir;
  }
  return dirs;
}

// A child process, terminated (SIGTERM, then SIGKILL) if still running when it goes. It also
// gets SIGTERM when this process dies by any means (kill -9 included; PR_SET_PDEATHSIG), so
// that no service is left running without its front end.
class Child {
 public:
  Child(const std::string& name, const std::vector<std::string>& args) : name_(name) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (access(argv[0], X_OK) != 0) {
      throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(errno));
    }
    const pid_t parent = getpid();
    // posix_spawn cannot set the parent-death signal: fork, and only system calls until exec.
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("cannot start " + args[0] + ": fork failed");
    if (pid_ == 0) {
      // The parent may have died before prctl: then the child is already an orphan.
      if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);
      execve(argv[0], argv.data(), environ);
      _exit(127);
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

int runRunCommand(const RunCommand& given) {
  RunCommand command = given;
  if (!command.resume.empty()) {
    if (command.out != RunCommand{}.out && command.out != command.resume) {
      throw ConfigError("--resume DIR continues in DIR: --out does not apply");
    }
    command.out = command.resume;
  }
  if (command.store.empty()) command.store = command.out + "/store";
  const std::string store_file = store::storeFile(command.store);
  if (!command.resume.empty()) {
    if (!std::filesystem::exists(store_file)) {
      throw ConfigError("--resume " + command.resume + ": no experiment store " + store_file);
    }
    if (!command.config.empty() || !command.sets.empty() || !command.experiment.empty()) {
      throw ConfigError(
          "--resume takes the experiment id and config from the store: give no "
          "config, --set or --experiment");
    }
    store::StoreOptions existing;
    existing.existing = true;
    store::ExperimentStore s(store_file, existing);
    const std::optional<store::ExperimentInfo> info = s.experiment();
    if (!info) throw ConfigError(store_file + " holds no experiment yet: start it afresh");
    if (info->finished_unix_ns != 0) {
      std::cerr << "[arl] experiment " << info->experiment_id << " in " << command.resume
                << " is finished; nothing to resume\n";
      return 0;
    }
    command.experiment = info->experiment_id;
    command.config = command.store + "/config.txtpb";
    std::ofstream(command.config) << info->config_text;
    std::cerr << "[arl] resuming experiment " << info->experiment_id << " from " << store_file
              << "\n";
  } else if (!command.no_store && std::filesystem::exists(store_file)) {
    throw ConfigError(command.out + " already holds an experiment store (" + store_file +
                      "): continue it with `arl run --resume " + command.out +
                      "`, or choose another --out");
  }
  const pb::ExperimentConfig config = loadConfig(command.config, command.sets);
  taskKind(config.task()).checkOverDds(config.task());
  if (command.workers < 0) throw ConfigError("--workers must be >= 0");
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
  if (!command.security.empty()) command.secure = true;
  // The identity of each child (role names as make-pki.sh's); none without --secure.
  const std::string person_role =
      "expert-" + (command.expert == "programmed"
                       ? std::string(kProgrammedExpertId)
                       : (command.expert_id.empty()
                              ? std::string(std::getenv("USER") ? std::getenv("USER") : "person")
                              : command.expert_id));
  std::map<std::string, std::string> identity;
  if (command.secure) {
    std::vector<std::string> roles = {"reward", "policy"};
    for (int i = 0; i < command.workers; ++i) roles.push_back("worker-" + std::to_string(i + 1));
    if (command.expert != "none") roles.push_back(person_role);
    identity = securityDirs(command, roles);
  }
  auto secured = [&](std::vector<std::string> args, const std::string& role) {
    if (command.secure) args.insert(args.end(), {"--security", identity.at(role)});
    return args;
  };

  // Refused before anything starts when the experiment is live on the domain: one sentence, and
  // no worker or expert of this run joins the live one. The services then only announce
  // themselves (--holder-window 0); a restarted one looks again.
  {
    dds::Participant looking(command.domain, "arl-run/" + experiment,
                             command.secure ? identity.at("policy") : std::string());
    dds::ExperimentRole policy_role(looking, experiment, "policy");
    dds::ExperimentRole reward_role(looking, experiment, "reward");
    policy_role.refuseIfHeld();
    reward_role.refuseIfHeld(std::chrono::milliseconds(0));
    if (shutdownRequested()) return 130;
  }
  const std::vector<std::string> announce_only = {"--holder-window", "0"};
  // Every child with the arguments it is (re)started with.
  std::vector<std::unique_ptr<Child>> services;
  std::map<std::string, std::vector<std::string>> args_of;
  auto launch = [&](const std::string& name, const std::vector<std::string>& args) {
    args_of[name] = args;
    return std::make_unique<Child>(name, args);
  };
  std::vector<std::string> reward_args = {bin + "/arl-reward"};
  if (!command.no_store) reward_args.insert(reward_args.end(), {"--store", command.store});
  services.push_back(
      launch("arl-reward", secured(with(with(reward_args, common), announce_only), "reward")));
  for (int i = 0; i < command.workers; ++i) {
    const std::string id = experiment + "-w" + std::to_string(i + 1);
    services.push_back(
        launch(id, secured({bin + "/arl-sim-worker", "--domain", std::to_string(command.domain),
                            "--worker-id", id, "--experiment", experiment},
                           "worker-" + std::to_string(i + 1))));
  }
  const std::vector<std::string> person = {"--domain", std::to_string(command.domain),
                                           "--experiment", experiment};
  std::vector<std::string> person_id;
  if (!command.expert_id.empty()) person_id = {"--expert-id", command.expert_id};
  if (command.expert == "programmed") {
    services.push_back(launch(
        "arl-expert",
        secured(
            with({bin + "/arl-expert", "programmed", "--expert-id", kProgrammedExpertId}, common),
            person_role)));
  } else if (command.expert == "web") {
    // arl-expert prints the page's URL; the run waits for the person's ratings.
    services.push_back(launch(
        "arl-expert",
        secured(
            with(with({bin + "/arl-expert", "web", "--listen", command.listen}, person), person_id),
            person_role)));
    std::cerr << "[arl] experiment " << experiment
              << ": the learner waits for your ratings on the page (Ctrl-C stops)\n";
  } else if (command.expert == "tty") {
    services.push_back(
        launch("arl-expert",
               secured(with(with({bin + "/arl-expert", "tty"}, person), person_id), person_role)));
  } else {  // none
    std::cerr << "[arl] experiment " << experiment << " waits for an expert on DDS domain "
              << command.domain << ", e.g.: arl-expert web --domain " << command.domain
              << " --experiment " << experiment
              << (command.secure
                      ? " --security PKI/expert-NAME (made by arl-make-pki PKI "
                        "expert-NAME, PKI: " +
                            (command.security.empty() ? command.out + "/pki" : command.security) +
                            ")"
                      : std::string())
              << "\n";
  }
  std::vector<std::string> policy_args =
      with(with({bin + "/arl-policy", "--out", command.out, "--min-workers",
                 // --workers 0: the workers already on the domain (a shared pool), at least one.
                 std::to_string(std::max(1, command.workers))},
                common),
           announce_only);
  if (command.no_store) {
    policy_args.push_back("--no-store");
  } else {
    policy_args.insert(policy_args.end(), {"--store", command.store});
  }
  // The terminal belongs to the person rating in it: the policy's progress line would garble it.
  if (!command.progress || command.expert == "tty") policy_args.push_back("--no-progress");
  std::unique_ptr<Child> policy = launch("arl-policy", secured(policy_args, "policy"));

  int code = 0;
  int restarts = 0;
  std::set<std::string> gone;  // services reported as gone for good
  auto describe = [](int c) {
    return c > 128 ? "signal " + std::to_string(c - 128) : "code " + std::to_string(c);
  };
  // Restarts a crashed service on the store (its state is there); false once out of tries.
  auto restart = [&](std::unique_ptr<Child>& child, int c) {
    if (command.no_store || restarts >= command.restarts) {
      std::cerr << "[arl] " << child->name() << " exited (" << describe(c) << "); "
                << command.restarts << " restarts used up: stopping (continue with `arl run "
                << "--resume " << command.out << "`)\n";
      return false;
    }
    ++restarts;
    std::cerr << "[arl] " << child->name() << " exited (" << describe(c)
              << "); restarting it on its store (restart " << restarts << " of " << command.restarts
              << ")\n";
    child = std::make_unique<Child>(child->name(), args_of.at(child->name()));
    return true;
  };
  auto stopAll = [&] {
    policy->stop();
    for (auto& s : services) s->stop();
  };
  for (;;) {
    // A service refused to start: the experiment is live on the domain (it said so, in one
    // sentence). Nothing was run; restarting would only be refused again.
    for (const auto& s : services) {
      int c = 0;
      if (s->name() == "arl-reward" && s->exited(&c) && c == kExitExperimentTaken) {
        stopAll();
        return c;
      }
    }
    if (policy->exited(&code)) {
      // Killed by a signal: restart it; an error exit (bad config, a store it cannot use) would
      // only fail again.
      if (code <= 128 || !restart(policy, code)) break;
    }
    if (shutdownRequested()) {
      std::cerr << "\n[arl] interrupted: stopping the experiment (continue it with `arl run "
                << "--resume " << command.out << "`)\n";
      stopAll();
      return 130;
    }
    for (auto& s : services) {
      int c = 0;
      if (gone.count(s->name()) || !s->exited(&c)) continue;
      if (s->name() == "arl-reward") {
        if (!restart(s, c)) {
          stopAll();
          return 2;
        }
      } else if (s->name() == "arl-expert" && command.expert == "programmed" && c > 128 &&
                 restarts < command.restarts) {
        // The programmed expert is a service like the others: killed, it is started again
        // (it rates every pending query anew, and the reward service keeps one rating each).
        ++restarts;
        std::cerr << "[arl] the programmed expert exited (" << describe(c)
                  << "); restarting it (restart " << restarts << " of " << command.restarts
                  << ")\n";
        s = launch(s->name(), args_of.at(s->name()));
      } else if (s->name() == "arl-expert") {
        // A person's client: the person decides whether to come back.
        gone.insert(s->name());
        std::cerr << "[arl] the expert left (" << describe(c)
                  << "); the experiment waits for an expert: start one with `arl-expert "
                  << "programmed --domain " << command.domain << " --experiment " << experiment
                  << " CONFIG` (or a rating client)\n";
      } else if (c > 128 && restarts < command.restarts) {
        // Under a new id: the dispatcher then sees the old worker's lease end and moves its
        // outstanding episodes at once (a worker back under the same id would have them wait
        // for --rollout-timeout).
        ++restarts;
        std::vector<std::string> args = args_of.at(s->name());
        const std::string id = s->name() + ".r" + std::to_string(restarts);
        *std::find(args.begin(), args.end(), s->name()) = id;
        std::cerr << "[arl] " << s->name() << " exited (" << describe(c) << "); starting " << id
                  << " in its place (restart " << restarts << " of " << command.restarts << ")\n";
        gone.insert(s->name());
        s = launch(id, args);
      } else {
        gone.insert(s->name());
        std::cerr << "[arl] " << s->name() << " exited early (" << describe(c)
                  << "); its rollouts go to the other workers\n";
      }
    }
    std::this_thread::sleep_for(5ms);
  }
  for (auto& s : services) s->terminate();
  for (auto& s : services) s->stop();
  // Where the CPU went: on a machine with few cores the services compete with the workers.
  std::cerr << "[arl] CPU seconds: " << policy->name() << " " << std::fixed << std::setprecision(2)
            << policy->cpuSeconds();
  for (const auto& s : services) std::cerr << ", " << s->name() << " " << s->cpuSeconds();
  std::cerr << "\n";
  return code;
}

namespace {

// What an experiment waits for, in words, from its statuses (empty: nothing, it is working).
std::string waitingFor(const arl::dds::ExperimentStatus& e, const arl::dds::ModelStatus* m,
                       bool model_alive) {
  if (e.finished()) return "";
  const std::string& w = e.waiting_for();
  if (w == "workers" || (w == "rollouts" && e.workers().size() <= e.quarantined_workers().size())) {
    return e.quarantined_workers().empty() ? "no worker" : "no worker (the others are quarantined)";
  }
  if (w == "rewards") {
    if (!m || !model_alive) return "reward service down";
    if (m->pending_queries() > 0) {
      const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
      std::ostringstream out;
      out << "a query pending for " << std::fixed << std::setprecision(0)
          << static_cast<double>(now - m->pending_since_unix_ns()) / 1e9 << " s";
      if (m->experts() == 0) out << ", no expert connected";
      return out.str();
    }
    return "the reward model";
  }
  return "";
}

}  // namespace

int runHolderCommand(int domain, double wait_seconds, const std::string& security,
                     const std::string& experiment, const std::string& role) {
  dds::Participant participant(domain, "arl-status", security);
  dds::ExperimentRole holders(participant, experiment, role);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(wait_seconds * 1000));
  std::optional<arl::dds::ExperimentHolder> h;
  while (!h && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
    h = holders.otherHolder();
  }
  if (!h) {
    std::cout << "experiment " << experiment << ": no live " << role << " service on domain "
              << domain << "\n";
    return 1;
  }
  std::cout << "experiment " << experiment << ": " << role << " held by " << dds::describeHolder(*h)
            << "\n";
  return 0;
}

int runStatusCommand(int domain, double wait_seconds, const std::string& security) {
  dds::Participant participant(domain, "arl-status", security);
  dds::Reader<arl::dds::ExperimentStatus> experiments(participant, topics::kExperimentStatus,
                                                      dds::TopicClass::kState);
  dds::Reader<arl::dds::ModelStatus> models(participant, topics::kModelStatus,
                                            dds::TopicClass::kState);
  dds::Reader<arl::dds::WorkerStatus> workers(participant, topics::kWorkerStatus,
                                              dds::TopicClass::kWorker);
  std::map<std::string, arl::dds::ExperimentStatus> e;
  std::map<std::string, arl::dds::ModelStatus> m;
  std::map<std::string, arl::dds::WorkerStatus> w;
  std::map<std::string, bool> model_alive;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(wait_seconds * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    for (const auto& s : experiments.take()) {
      if (s.valid()) e[s.data.experiment_id()] = s.data;
    }
    for (const auto& s : models.take()) {
      if (s.valid()) {
        m[s.data.experiment_id()] = s.data;
        model_alive[s.data.experiment_id()] = true;
      } else if (s.info.instance_state != eprosima::fastdds::dds::ALIVE_INSTANCE_STATE) {
        for (auto& [id, status] : m) {  // the instance's key is its experiment id
          if (models.raw()->lookup_instance(&status) == s.info.instance_handle) {
            model_alive[id] = false;
          }
        }
      }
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
                << " pending queries, noise std " << it->second.noise_std() << ", "
                << it->second.experts() << " expert(s) connected"
                << (model_alive[id] ? "" : " (reward service down)") << "\n";
      if (!it->second.asking().empty()) std::cout << "  learner: " << it->second.asking() << "\n";
    }
    const std::string waits = waitingFor(s, it == m.end() ? nullptr : &it->second, model_alive[id]);
    if (!waits.empty()) std::cout << "  waiting for: " << waits << "\n";
    for (const std::string& q : s.quarantined_workers()) {
      std::cout << "  worker " << q << " quarantined (bad results)\n";
    }
    // What the services refused (issue 11): results and announcements at the policy service,
    // ratings at the reward service, by reason.
    auto rejected = [](const char* who, const std::vector<std::string>& reasons,
                       const std::vector<std::uint64_t>& counts) {
      if (reasons.empty()) return;
      std::cout << "  rejected by " << who << ":";
      for (std::size_t i = 0; i < reasons.size() && i < counts.size(); ++i) {
        std::cout << (i ? ", " : " ") << reasons[i] << " " << counts[i];
      }
      std::cout << "\n";
    };
    rejected("the policy service", s.rejection_reasons(), s.rejection_counts());
    if (s.audited_results() > 0) {
      std::cout << "  results audited (re-executed): " << s.audited_results() << "\n";
    }
    if (it != m.end()) {
      rejected("the reward service", it->second.rejection_reasons(), it->second.rejection_counts());
    }
  }
  for (const auto& [id, s] : w) {
    std::cout << "worker " << id << " serving "
              << (s.experiment_id().empty() ? std::string("any experiment") : s.experiment_id())
              << ", outstanding " << s.outstanding() << "\n";
  }
  return 0;
}

int runStoresStatus(const std::vector<std::string>& dirs) {
  // Every store under the directories given: finished experiments, and stopped ones.
  std::vector<std::string> files;
  for (const std::string& d : dirs) {
    if (std::filesystem::is_regular_file(d)) {
      files.push_back(d);
      continue;
    }
    if (!std::filesystem::is_directory(d)) throw ConfigError(d + ": no such directory");
    for (const auto& e : std::filesystem::recursive_directory_iterator(d)) {
      if (e.path().filename() == "experiment.sqlite") files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    try {
      store::StoreOptions existing;
      existing.existing = true;
      store::ExperimentStore s(f, existing);
      const std::optional<store::ExperimentInfo> info = s.experiment();
      if (!info) {
        std::cout << f << ": no experiment yet\n";
        continue;
      }
      const auto checkpoints = s.checkpoints();
      const std::size_t ratings = s.ratings().size();
      std::cout << "experiment " << info->experiment_id << " (" << f << ") ";
      if (info->finished_unix_ns != 0) {
        const nlohmann::json summary = nlohmann::json::parse(info->summary_json);
        std::cout << "finished: " << summary.value("rollouts", 0) << " rollouts, " << ratings
                  << " ratings, final true reward " << std::fixed << std::setprecision(1)
                  << summary["final_reward"]["mean"].get<double>() << "\n";
      } else {
        std::cout << "stopped after iteration " << checkpoints.size() << ", " << ratings
                  << " ratings stored (continue with `arl run --resume DIR`)\n";
      }
    } catch (const std::exception& e) {
      std::cout << f << ": unreadable: " << e.what() << "\n";
    }
  }
  if (files.empty()) std::cout << "no experiment store found\n";
  return 0;
}

}  // namespace arl
