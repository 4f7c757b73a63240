// What `arl experiment` (and later `arl run`) writes: a CSV per seed, summary.json, and a
// two-panel SVG of reward and queries against rollouts in the style of the paper's Fig. 4.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "arl.pb.h"
#include "services/experiment/experiment.h"

namespace arl {

struct SeedRun {
  std::uint64_t seed = 0;
  ExperimentResult result;
  double simulation_seconds = 0.0;  // time spent inside the task's execute()
  double wall_seconds = 0.0;
  // Ground truth of every rollout in episode order (filled by `arl experiment`; may be empty).
  std::vector<double> rollout_ground_truth;
};

// One line of a plot: the mean over seeds, iteration by iteration.
struct Curve {
  std::string label;
  std::vector<double> rollouts;
  std::vector<double> reward_mean;
  std::vector<double> reward_std;
  std::vector<double> queries_mean;
};

void writeSeedCsv(const std::string& path, const SeedRun& run);
// Whether any iteration carries the reward model's diagnostics (not in vanilla RL).
bool hasDiagnostics(const SeedRun& run);
// Per iteration: the query loop (queries asked, why it stopped, u and sigma ratio of its last
// nomination), the hyperparameters against the iteration's outcome spread, mu's range and rank
// correlation with the ground truth, and REPS's eta, KLs and effective sample size.
void writeDiagnosticsCsv(const std::string& path, const SeedRun& run);
// Every query the expert answered: iteration, episode, rating, sigma(o+)/sqrt(beta).
void writeQueriesCsv(const std::string& path, const SeedRun& run);
// Everything but wall_seconds is a function of the configuration alone.
nlohmann::json summarize(const std::string& task, const std::string& acquisition,
                         const std::vector<SeedRun>& runs, double wall_seconds);
Curve curveFromSummary(const nlohmann::json& summary, const std::string& label);
void writeCurvesSvg(const std::string& path, const std::string& title,
                    const std::vector<Curve>& curves);
void writeJson(const std::string& path, const nlohmann::json& value);

// Creates `dir` if needed and checks that it can be written to, so that a run fails before its
// first rollout, not after its last. Throws std::runtime_error naming the folder and the reason.
void prepareOutputDirectory(const std::string& dir);

// Everything an experiment directory holds: seed-K.csv and queries-K.csv per seed,
// ratings-K.jsonl (the expert's answers, the transfer format of services/wiring/prior_ratings.h),
// summary.json, timing.json, curves.svg and config.txt (the effective configuration), and the
// task's own files (TaskKind::reportFiles: grasp labels, say).
// Written atomically as a set (temporary names, renamed once all are complete; summary.json
// last), and per-seed files of an earlier run that are not part of this one are removed.
// Returns the summary.
nlohmann::json writeExperimentOutputs(const std::string& dir, const pb::ExperimentConfig& config,
                                      const std::vector<SeedRun>& runs, double wall_seconds,
                                      int jobs);

}  // namespace arl
