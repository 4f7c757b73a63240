#include "clients/arl/experiment_command.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include <google/protobuf/text_format.h>

#include "clients/expert/programmed_expert.h"
#include "services/wiring/config.h"
#include "sim/task_registry.h"

namespace arl {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

SeedRun runSeed(const pb::ExperimentConfig& config, const std::function<void(int, int)>& tick) {
  const std::unique_ptr<Task> task = makeTask(config.task());
  const ExperimentOptions options = toExperimentOptions(config);
  const ProgrammedExpert expert(config.expert().noise_std(), config.seed());
  // A task that changes mid-run (a grasp hand whose joint fails, Fig. 10): episodes from the
  // kind's changesAtEpisode on run on the changed task.
  const TaskKind& kind = taskKind(config.task());
  const std::optional<std::uint64_t> change = kind.changesAtEpisode(config.task());
  const std::unique_ptr<Task> changed =
      change ? kind.makeForEpisode(config.task(), *change) : nullptr;
  const std::function<double(const Outcome&)> hand_coded = kind.handCodedReward(config);
  SeedRun run;
  run.seed = config.seed();
  const auto t0 = Clock::now();
  const RolloutExecutor execute = [&](const Episode& e) {
    const auto s0 = Clock::now();
    const Task& t = change && e.id >= *change ? *changed : *task;
    Rollout r = t.execute(e.omega, e.context, e.seed);
    run.simulation_seconds += secondsSince(s0);
    run.rollout_ground_truth.push_back(r.ground_truth);
    return r;
  };
  const RatingSource rate = [&](const Episode& e, const Rollout& r) {
    if (hand_coded) return hand_coded(r.outcome);
    return expert.rateOnScale(e.id, r.ground_truth, config.query().scale_min(),
                              config.query().scale_max());
  };
  int last_rollouts = 0, last_queries = 0;
  run.result = runExperiment(*task, options, execute, rate, [&](const IterationRecord& rec) {
    tick(rec.rollouts - last_rollouts, rec.queries - last_queries);
    last_rollouts = rec.rollouts;
    last_queries = rec.queries;
  });
  run.wall_seconds = secondsSince(t0);
  return run;
}

}  // namespace

int runExperimentCommand(const ExperimentCommand& command) {
  const pb::ExperimentConfig base = loadConfig(command.config, command.sets);
  if (command.seeds < 1) {
    throw ConfigError("--seeds must be at least 1, got " + std::to_string(command.seeds));
  }
  if (command.jobs < 0) {
    throw ConfigError("--jobs must be at least 1 (or 0: one per core), got " +
                      std::to_string(command.jobs));
  }
  // Before any rollout: a run that cannot write its results should not spend its time first.
  prepareOutputDirectory(command.out);
  const int n = command.seeds;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::min(n, command.jobs > 0 ? command.jobs : cores);

  std::vector<SeedRun> runs(static_cast<std::size_t>(n));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  std::atomic<int> next{0};
  std::atomic<int> done{0}, rollouts{0}, queries{0};
  std::mutex print;
  const bool tty = command.progress && isatty(fileno(stderr));
  const int total = n * static_cast<int>(base.total_rollouts());
  auto show = [&] {
    if (!tty) return;
    std::lock_guard<std::mutex> lock(print);
    std::fprintf(stderr, "\r[arl] seeds %d/%d  rollouts %d/%d  queries %d   ", done.load(), n,
                 rollouts.load(), total, queries.load());
    std::fflush(stderr);
  };
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) {
        try {
          pb::ExperimentConfig config = base;
          config.set_seed(base.seed() + static_cast<std::uint64_t>(i));
          runs[static_cast<std::size_t>(i)] = runSeed(config, [&](int r, int q) {
            rollouts += r;
            queries += q;
            show();
          });
        } catch (...) {
          errors[static_cast<std::size_t>(i)] = std::current_exception();
        }
        ++done;
        show();
      }
    });
  }
  for (std::thread& t : pool) t.join();
  if (tty) std::fprintf(stderr, "\n");
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  const double wall = secondsSince(t0);

  const nlohmann::json summary = writeExperimentOutputs(command.out, base, runs, wall, jobs);
  const std::string task = taskName(base);
  const std::string acquisition = acquisitionName(base);
  std::cout << task << " " << acquisition << ": final true reward "
            << summary["final_reward"]["mean"].get<double>() << " +- "
            << summary["final_reward"]["std"].get<double>() << ", queries median "
            << summary["queries"]["median"].get<double>() << " (max "
            << summary["queries"]["max"].get<double>() << "), " << n << " seeds, " << wall
            << " s -> " << command.out << "\n";
  return 0;
}

int runPlotCommand(const std::vector<std::string>& dirs, const std::string& out,
                   const std::string& title) {
  std::vector<Curve> curves;
  for (const std::string& spec : dirs) {
    const auto eq = spec.find('=');
    const std::string dir = spec.substr(0, eq);
    std::ifstream in(dir + "/summary.json");
    if (!in) throw std::runtime_error(dir + "/summary.json: cannot open");
    const nlohmann::json summary = nlohmann::json::parse(in);
    const std::string label = eq == std::string::npos ? summary.at("acquisition").get<std::string>()
                                                      : spec.substr(eq + 1);
    curves.push_back(curveFromSummary(summary, label));
  }
  writeCurvesSvg(out, title, curves);
  return 0;
}

}  // namespace arl
