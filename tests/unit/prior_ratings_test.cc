// Tests reward transfer's data path (Fig. 11): ratings written as JSON lines by one experiment
// read back bit for bit as another's prior D, bad lines named, and an experiment started from
// them with no queries allowed learns from them alone.
#include "services/wiring/prior_ratings.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "clients/expert/programmed_expert.h"
#include "services/wiring/config.h"

namespace arl {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("arl-prior-" + std::to_string(getpid()) + "-" + name))
      .string();
}

void writeFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string errorOf(const std::string& path, int dim) {
  try {
    readPriorRatings(path, dim);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

ExperimentResult run(const pb::ExperimentConfig& config) {
  const std::unique_ptr<Task> task = makeTask(config.task());
  const ProgrammedExpert expert(config.expert().noise_std(), config.seed());
  return runExperiment(
      *task, toExperimentOptions(config),
      [&](const Episode& e) { return task->execute(e.omega, e.context, e.seed); },
      [&](const Episode& e, const Rollout& r) { return expert.rate(e.id, r.ground_truth); });
}

TEST(PriorRatingsTest, WrittenRatingsReadBackExactly) {
  std::vector<Query> queries(2);
  queries[0] = Query{7, 0, (Outcome(3) << 0.1, 1.0 / 3.0, -2.5e-7).finished(), 123.456789012345, 4};
  queries[1] = Query{19, 2, (Outcome(3) << 17.25, 8.0, 1e300).finished(), -999.0, 3.5};
  const std::string path = tempPath("roundtrip.jsonl");
  writeRatingsJsonl(path, queries);
  const std::vector<PriorRating> back = readPriorRatings(path, 3);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].outcome, queries[i].outcome);  // bit for bit
    EXPECT_EQ(back[i].rating, queries[i].rating);
  }
  std::filesystem::remove(path);
}

// Each line names the expert who gave that rating (a person's, or another expert's, over DDS),
// not the programmed expert for all: an in-process run's provenance names nobody.
TEST(PriorRatingsTest, EachRatingNamesTheExpertWhoGaveIt) {
  std::vector<Query> queries(3);
  for (std::size_t i = 0; i < 3; ++i) queries[i] = Query{i, 0, Outcome::Constant(1, 0.5), 1.0, 1};
  std::vector<RatingProvenance> provenance(2);
  provenance[0].expert_id = "alice";
  provenance[0].client_kind = "web";
  const std::string path = tempPath("provenance.jsonl");
  writeRatingsJsonl(path, queries, provenance);
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].find("\"expert_id\":\"alice\""), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("\"expert_id\":\"programmed\""), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("\"expert_id\":\"programmed\""), std::string::npos) << lines[2];
  std::filesystem::remove(path);
}

TEST(PriorRatingsTest, ReadsTheStoreExportFormatAndIgnoresExtraKeys) {
  const std::string path = tempPath("export.jsonl");
  writeFile(path,
            "{\"episode_id\": 3, \"query_id\": 1, \"expert_id\": \"web:anna\", \"iteration\": 0, "
            "\"unix_time_ns\": 1765000000000000000, \"outcome\": [1, 2.5], \"rating\": 700}\n"
            "\n"
            "{\"rating\": -20.5, \"outcome\": [0, 0]}\n");
  const std::vector<PriorRating> r = readPriorRatings(path, 2);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].outcome, (Outcome(2) << 1.0, 2.5).finished());
  EXPECT_EQ(r[0].rating, 700.0);
  EXPECT_EQ(r[1].rating, -20.5);
  std::filesystem::remove(path);
}

TEST(PriorRatingsTest, BadLinesAreNamed) {
  const std::string path = tempPath("bad.jsonl");
  writeFile(path, "{\"outcome\": [1, 2], \"rating\": 1}\n{\"outcome\": [1, 2]}\n");
  EXPECT_NE(errorOf(path, 2).find(path + ":2: needs"), std::string::npos) << errorOf(path, 2);
  writeFile(path, "{\"outcome\": [1, 2, 3], \"rating\": 1}\n");
  EXPECT_NE(errorOf(path, 2).find(":1: the outcome has 3 values, the task's 2"), std::string::npos);
  writeFile(path, "{\"outcome\": [1, 2], \"rating\": 1}\nnot json\n");
  EXPECT_NE(errorOf(path, 2).find(":2: not JSON"), std::string::npos);
  writeFile(path, "");
  EXPECT_NE(errorOf(path, 2).find("holds no ratings"), std::string::npos);
  EXPECT_NE(errorOf(tempPath("missing.jsonl"), 2).find("cannot open"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(PriorRatingsTest, TransferWithNoQueriesLearnsFromThePriorAlone) {
  // A source experiment's ratings, written as `arl experiment` writes ratings-K.jsonl.
  pb::ExperimentConfig source =
      loadConfig(std::string(ARL_SOURCE_DIR) + "/configs/via2_budget20.txtpb", {});
  const ExperimentResult learned = run(source);
  ASSERT_GE(learned.queries.size(), 5u);
  const std::string path = tempPath("transfer.jsonl");
  writeRatingsJsonl(path, learned.queries, learned.provenance);

  // A new run (another seed) that may not ask: without the prior it cannot learn anything
  // (mu = 0 everywhere), with it it does, and it asks nothing.
  pb::ExperimentConfig target = source;
  target.set_seed(17);
  target.mutable_query()->set_no_queries(true);
  const ExperimentResult blind = run(target);
  EXPECT_TRUE(blind.queries.empty());
  target.mutable_reward_model()->set_prior_ratings(path);
  const ExperimentOptions options = toExperimentOptions(target);
  EXPECT_EQ(options.prior_ratings.size(), learned.queries.size());
  EXPECT_TRUE(std::isinf(options.acquisition.lambda));
  const ExperimentResult transferred = run(target);
  EXPECT_TRUE(transferred.queries.empty());
  EXPECT_EQ(transferred.iterations.back().queries, 0);
  std::cout << "learned " << learned.final_true_reward << ", blind " << blind.final_true_reward
            << ", transferred " << transferred.final_true_reward << "\n";
  EXPECT_GT(transferred.final_true_reward, blind.final_true_reward + 50.0);
  EXPECT_GT(transferred.final_true_reward, 990.0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace arl
