// Tests the in-process experiment runner end to end (learning, determinism) and its report.
#include "services/experiment/experiment.h"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "clients/expert/programmed_expert.h"
#include "services/wiring/config.h"
#include "services/wiring/report.h"

namespace arl {
namespace {

struct RunResult {
  ExperimentResult result;
  int executions = 0;
  int ratings = 0;
};

RunResult runConfig(const pb::ExperimentConfig& config) {
  const std::unique_ptr<Task> task = makeTask(config.task());
  const ExperimentOptions options = toExperimentOptions(config);
  const ProgrammedExpert expert(config.expert().noise_std(), config.seed());
  RunResult run;
  run.result = runExperiment(
      *task, options,
      [&](const Episode& e) {
        ++run.executions;
        return task->execute(e.omega, e.context, e.seed);
      },
      [&](const Episode& e, const Rollout& r) {
        ++run.ratings;
        return expert.rate(e.id, r.ground_truth);
      });
  return run;
}

RunResult runConfig(const std::string& text) {
  const pb::ExperimentConfig config = parseConfig(text, "experiment_test");
  validateConfig(config);
  return runConfig(config);
}

const char* const kViaPointPi = "task { via_point {} } total_rollouts: 400 query { budget: 10 }";

TEST(ExperimentTest, ViaPointWithPiLearnsWithFewQueries) {
  // The shipped Table II config: one via point, distance outcome, PI, a budget of 10 ratings,
  // programmed expert with noise 20. (The paper's cold start from one rating does not learn
  // here: docs/RESULTS.md.)
  const RunResult run =
      runConfig(loadConfig(std::string(ARL_SOURCE_DIR) + "/configs/via1_budget10.txtpb", {}));
  const ExperimentResult& r = run.result;
  ASSERT_EQ(r.iterations.size(), 20u);  // 400 rollouts / 20 per iteration
  EXPECT_EQ(run.executions, 400);
  const int queries = r.iterations.back().queries;
  EXPECT_EQ(queries, static_cast<int>(r.queries.size()));
  EXPECT_EQ(run.ratings, queries);
  EXPECT_LE(queries, 10);
  EXPECT_GE(queries, 1);
  EXPECT_GE(r.final_true_reward, 990.0)
      << "initial " << r.initial_true_reward << ", queries " << queries;
  EXPECT_EQ(r.final_true_reward, r.iterations.back().true_reward);
  EXPECT_GT(r.final_true_reward, r.initial_true_reward);
  // Bookkeeping along the way.
  for (std::size_t i = 0; i < r.iterations.size(); ++i) {
    EXPECT_EQ(r.iterations[i].iteration, static_cast<int>(i));
    EXPECT_EQ(r.iterations[i].rollouts, 20 * static_cast<int>(i + 1));
    if (i > 0) {
      EXPECT_GE(r.iterations[i].queries, r.iterations[i - 1].queries);
    }
  }
  for (const Query& q : r.queries) EXPECT_EQ(q.outcome.size(), 1);
}

TEST(ExperimentTest, SameConfigGivesIdenticalRecords) {
  const RunResult a = runConfig(kViaPointPi);
  const RunResult b = runConfig(kViaPointPi);
  ASSERT_EQ(a.result.iterations.size(), b.result.iterations.size());
  for (std::size_t i = 0; i < a.result.iterations.size(); ++i) {
    const IterationRecord& x = a.result.iterations[i];
    const IterationRecord& y = b.result.iterations[i];
    SCOPED_TRACE("iteration " + std::to_string(i));
    EXPECT_EQ(x.iteration, y.iteration);
    EXPECT_EQ(x.rollouts, y.rollouts);
    EXPECT_EQ(x.queries, y.queries);
    EXPECT_EQ(x.true_reward, y.true_reward);
    EXPECT_EQ(x.predicted_reward, y.predicted_reward);
    EXPECT_EQ(x.update.sample_kl, y.update.sample_kl);
    EXPECT_EQ(x.update.policy_kl, y.update.policy_kl);
    EXPECT_EQ(x.update.eta, y.update.eta);
    EXPECT_EQ(x.update.evaluations, y.update.evaluations);
  }
  ASSERT_EQ(a.result.queries.size(), b.result.queries.size());
  for (std::size_t i = 0; i < a.result.queries.size(); ++i) {
    EXPECT_EQ(a.result.queries[i].episode_id, b.result.queries[i].episode_id);
    EXPECT_EQ(a.result.queries[i].rating, b.result.queries[i].rating);
    EXPECT_EQ(a.result.queries[i].outcome, b.result.queries[i].outcome);
  }
  EXPECT_EQ(a.result.final_hyperparameters.noise_std, b.result.final_hyperparameters.noise_std);

  // A different seed is a different experiment (so the comparison above is not vacuous).
  const RunResult c = runConfig(std::string(kViaPointPi) + " seed: 2");
  bool differs = false;
  for (std::size_t i = 0; i < c.result.iterations.size(); ++i) {
    differs |= c.result.iterations[i].true_reward != a.result.iterations[i].true_reward;
  }
  EXPECT_TRUE(differs);
}

TEST(ExperimentTest, VanillaRatesEveryRollout) {
  const RunResult run = runConfig(
      "task { via_point {} } total_rollouts: 100 acquisition: VANILLA "
      "policy_search { rollouts_per_iteration: 10 }");
  ASSERT_EQ(run.result.iterations.size(), 10u);
  EXPECT_EQ(run.ratings, 100);
  EXPECT_EQ(run.result.iterations.back().queries, 100);
  // Every rating is logged, once, in episode order (the same log as the distributed run's).
  ASSERT_EQ(run.result.queries.size(), 100u);
  for (std::size_t i = 0; i < run.result.queries.size(); ++i) {
    EXPECT_EQ(run.result.queries[i].episode_id, i);
    EXPECT_EQ(run.result.queries[i].iteration, static_cast<int>(i / 10));
  }
}

TEST(ExperimentTest, InitialPolicyIsSeededGaussian) {
  ExperimentOptions o;
  o.initial_std = 0.5;
  o.initial_mean_std = 0.0;
  const GaussianPolicy zero = initialPolicy(4, o);
  EXPECT_EQ(zero.mean(), Eigen::VectorXd::Zero(4));
  EXPECT_EQ(zero.covariance(), Eigen::MatrixXd::Identity(4, 4) * 0.25);
  o.initial_mean_std = 1.0;
  const GaussianPolicy a = initialPolicy(4, o), b = initialPolicy(4, o);
  EXPECT_EQ(a.mean(), b.mean());
  EXPECT_GT(a.mean().norm(), 0.0);
  o.seed = 2;
  EXPECT_NE(initialPolicy(4, o).mean(), a.mean());
}

TEST(ExperimentTest, RejectsTooFewRollouts) {
  const pb::ExperimentConfig c = parseConfig("task { via_point {} }", "c");
  const auto task = makeTask(c.task());
  ExperimentOptions o = toExperimentOptions(c);
  o.total_rollouts = 5;
  EXPECT_THROW(runExperiment(
                   *task, o, [&](const Episode& e) { return task->execute(e.omega, e.context, 0); },
                   [](const Episode&, const Rollout&) { return 0.0; }),
               std::invalid_argument);
}

TEST(ProgrammedExpertTest, RatingIsTruthPlusSeededNoise) {
  const ProgrammedExpert exact(0.0, 1);
  EXPECT_EQ(exact.rate(5, 812.5), 812.5);
  const ProgrammedExpert noisy(20.0, 1);
  EXPECT_EQ(noisy.rate(5, 800.0), noisy.rate(5, 800.0));  // per-episode seeding
  EXPECT_NE(noisy.rate(5, 800.0), noisy.rate(6, 800.0));
  EXPECT_NE(noisy.rate(5, 800.0), ProgrammedExpert(20.0, 2).rate(5, 800.0));
  // The noise has std 20: check the sample std over many episodes.
  double sum = 0.0, sq = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double e = noisy.rate(static_cast<std::uint64_t>(i), 100.0) - 100.0;
    sum += e;
    sq += e * e;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.6);  // 4.2 standard errors
  EXPECT_NEAR(std::sqrt(sq / n - mean * mean), 20.0, 0.5);
  EXPECT_THROW(ProgrammedExpert(-1.0, 1), std::invalid_argument);
}

// --- the report -------------------------------------------------------------------------------

IterationRecord record(int iteration, int rollouts, int queries, double reward) {
  IterationRecord r;
  r.iteration = iteration;
  r.rollouts = rollouts;
  r.queries = queries;
  r.true_reward = reward;
  r.predicted_reward = reward - 10.0;
  r.update.sample_kl = 0.5;
  r.update.policy_kl = 1.5;
  r.update.eta = 2.5;
  return r;
}

SeedRun fakeRun(std::uint64_t seed, std::vector<IterationRecord> iterations) {
  SeedRun run;
  run.seed = seed;
  run.result.iterations = std::move(iterations);
  run.result.final_true_reward = run.result.iterations.back().true_reward;
  run.wall_seconds = 99.0;  // per-seed time is not in the summary
  return run;
}

// On a bounded rating bar the programmed expert gives a noisy rating beyond an end at that end,
// as a person would: in-process and over DDS alike (the reward service refuses one outside).
TEST(ProgrammedExpertTest, RatingsOnABoundedScaleStayOnIt) {
  const ProgrammedExpert expert(20.0, 3);
  int clamped = 0;
  for (std::uint64_t e = 0; e < 200; ++e) {
    const double free = expert.rate(e, 995.0);
    const double bar = expert.rateOnScale(e, 995.0, 0.0, 1000.0);
    EXPECT_GE(bar, 0.0);
    EXPECT_LE(bar, 1000.0);
    EXPECT_EQ(bar, std::min(free, 1000.0));
    clamped += free > 1000.0;
  }
  EXPECT_GT(clamped, 20);  // the case was exercised
  EXPECT_EQ(expert.rateOnScale(7, -50.0, -10.0, 10.0), -10.0);
}

TEST(ReportTest, SummarizeTwoSeedsByHand) {
  // Seed 3: 500 -> 700 with 1 -> 3 queries; seed 8: 600 -> 900 with 2 -> 10 queries.
  const std::vector<SeedRun> runs = {
      fakeRun(3, {record(0, 20, 1, 500.0), record(1, 40, 3, 700.0)}),
      fakeRun(8, {record(0, 20, 2, 600.0), record(1, 40, 10, 900.0)})};
  const nlohmann::json s = summarize("via_point_1_distance", "PI", runs, 12.5);
  EXPECT_EQ(s.at("task"), "via_point_1_distance");
  EXPECT_EQ(s.at("acquisition"), "PI");
  EXPECT_EQ(s.at("seeds").get<int>(), 2);
  EXPECT_EQ(s.at("rollouts").get<int>(), 40);
  // Final rewards 700 and 900: mean 800, sample std sqrt((100^2 + 100^2) / 1) = 141.421356.
  EXPECT_NEAR(s.at("final_reward").at("mean").get<double>(), 800.0, 1e-9);
  EXPECT_NEAR(s.at("final_reward").at("std").get<double>(), std::sqrt(20000.0), 1e-6);
  // Final queries 3 and 10: median 6.5, mean 6.5, max 10.
  EXPECT_NEAR(s.at("queries").at("median").get<double>(), 6.5, 1e-12);
  EXPECT_NEAR(s.at("queries").at("mean").get<double>(), 6.5, 1e-12);
  EXPECT_NEAR(s.at("queries").at("max").get<double>(), 10.0, 1e-12);
  const nlohmann::json& per = s.at("per_seed");
  ASSERT_EQ(per.size(), 2u);
  EXPECT_EQ(per[0].at("seed").get<std::uint64_t>(), 3u);
  EXPECT_NEAR(per[0].at("final_reward").get<double>(), 700.0, 1e-9);
  EXPECT_EQ(per[0].at("queries").get<int>(), 3);
  EXPECT_EQ(per[1].at("seed").get<std::uint64_t>(), 8u);
  EXPECT_NEAR(per[1].at("final_reward").get<double>(), 900.0, 1e-9);
  EXPECT_EQ(per[1].at("queries").get<int>(), 10);
  EXPECT_NEAR(s.at("wall_seconds").get<double>(), 12.5, 1e-9);
  // The learning curve, iteration by iteration, across seeds.
  const nlohmann::json& curve = s.at("curve");
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_EQ(curve[0].at("rollouts").get<int>(), 20);
  EXPECT_NEAR(curve[0].at("reward_mean").get<double>(), 550.0, 1e-9);
  EXPECT_NEAR(curve[0].at("reward_std").get<double>(), std::sqrt(5000.0), 1e-6);
  EXPECT_NEAR(curve[0].at("queries_mean").get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(curve[1].at("reward_mean").get<double>(), 800.0, 1e-9);
  EXPECT_NEAR(curve[1].at("queries_mean").get<double>(), 6.5, 1e-9);
  for (const char* key : {"task", "acquisition", "seeds", "rollouts", "final_reward", "queries",
                          "per_seed", "wall_seconds"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
}

TEST(ReportTest, SummarizeOddSeedsMedianDiffersFromMean) {
  // Final queries 2, 3, 10: median 3, mean 5, max 10. Rewards 700, 900, 950: mean 850,
  // sample std sqrt((150^2 + 50^2 + 100^2) / 2) = sqrt(17500).
  const std::vector<SeedRun> runs = {fakeRun(1, {record(0, 10, 2, 700.0)}),
                                     fakeRun(2, {record(0, 10, 10, 900.0)}),
                                     fakeRun(3, {record(0, 10, 3, 950.0)})};
  const nlohmann::json s = summarize("five_link", "EI", runs, 1.0);
  EXPECT_EQ(s.at("seeds").get<int>(), 3);
  EXPECT_NEAR(s.at("queries").at("median").get<double>(), 3.0, 1e-12);
  EXPECT_NEAR(s.at("queries").at("mean").get<double>(), 5.0, 1e-12);
  EXPECT_NEAR(s.at("queries").at("max").get<double>(), 10.0, 1e-12);
  EXPECT_NEAR(s.at("final_reward").at("mean").get<double>(), 850.0, 1e-9);
  EXPECT_NEAR(s.at("final_reward").at("std").get<double>(), std::sqrt(17500.0), 1e-6);
}

TEST(ReportTest, WriteSeedCsv) {
  const SeedRun run = fakeRun(3, {record(0, 20, 1, 500.0), record(1, 40, 3, 700.25)});
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("arl_report_test_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  writeSeedCsv(path, run);
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::remove(path.c_str());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "iteration,rollouts,queries,true_reward,predicted_reward,sample_kl,policy_kl,eta");
  EXPECT_EQ(lines[1], "0,20,1,500,490,0.5,1.5,2.5");
  EXPECT_EQ(lines[2], "1,40,3,700.25,690.25,0.5,1.5,2.5");
}

// A scratch folder removed at the end of the test.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("arl_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ReportTest, OutputFolderIsCheckedBeforeAnyWork) {
  ScratchDir d("outcheck");
  std::filesystem::create_directories(d.path);
  const std::filesystem::path file = d.path / "a-file";
  std::ofstream(file) << "x";
  // A folder inside a regular file cannot be made; an existing file is not a folder.
  try {
    prepareOutputDirectory((file / "results").string());
    ADD_FAILURE() << "accepted a folder inside a file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the output folder"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(prepareOutputDirectory(file.string()), std::runtime_error);
  // A good folder is created, and nothing is left behind by the check.
  const std::filesystem::path ok = d.path / "new" / "nested";
  prepareOutputDirectory(ok.string());
  EXPECT_TRUE(std::filesystem::is_directory(ok));
  EXPECT_TRUE(std::filesystem::is_empty(ok));
}

TEST(ReportTest, OutputsAreReplacedAsASetAndStaleSeedsRemoved) {
  ScratchDir d("atomic");
  const pb::ExperimentConfig config = parseConfig("task { via_point {} }", "c");
  const std::vector<SeedRun> three = {fakeRun(1, {record(0, 20, 1, 500.0)}),
                                      fakeRun(2, {record(0, 20, 1, 600.0)}),
                                      fakeRun(3, {record(0, 20, 1, 700.0)})};
  writeExperimentOutputs(d.path.string(), config, three, 1.0, 1);
  for (const char* f : {"seed-1.csv", "seed-3.csv", "queries-2.csv", "summary.json", "timing.json",
                        "curves.svg", "config.txt"}) {
    EXPECT_TRUE(std::filesystem::exists(d.path / f)) << f;
  }
  const std::string summary_three = slurp(d.path / "summary.json");

  // A failure part-way (summary.json cannot be written) leaves the previous set untouched and
  // no temporary file behind.
  std::filesystem::create_directories(d.path / ".summary.json.partial");  // blocks that write
  const std::vector<SeedRun> one = {fakeRun(1, {record(0, 20, 1, 900.0)})};
  EXPECT_THROW(writeExperimentOutputs(d.path.string(), config, one, 1.0, 1), std::runtime_error);
  EXPECT_EQ(slurp(d.path / "summary.json"), summary_three);
  EXPECT_NE(slurp(d.path / "seed-1.csv").find(",500,"), std::string::npos);
  for (const auto& e : std::filesystem::directory_iterator(d.path)) {
    const std::string name = e.path().filename().string();
    if (name != ".summary.json.partial") {
      EXPECT_EQ(name.find(".partial"), std::string::npos) << name;
    }
  }
  std::filesystem::remove(d.path / ".summary.json.partial");

  // A run with fewer seeds replaces the set: the earlier run's seed-2 and seed-3 files go.
  writeExperimentOutputs(d.path.string(), config, one, 1.0, 1);
  EXPECT_NE(slurp(d.path / "seed-1.csv").find(",900,"), std::string::npos);
  for (const char* f : {"seed-2.csv", "seed-3.csv", "queries-2.csv", "queries-3.csv"}) {
    EXPECT_FALSE(std::filesystem::exists(d.path / f)) << f;
  }
  EXPECT_NE(slurp(d.path / "summary.json"), summary_three);
}

}  // namespace
}  // namespace arl
