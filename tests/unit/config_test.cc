// Tests the configuration layer: text-format parsing errors, validation, --set merging, conversion.
#include "services/wiring/config.h"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/five_link/five_link_task.h"
#include "sim/via_point/via_point_task.h"

namespace arl {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return "";
}

// A temporary file, removed at the end of the test.
class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    path_ =
        (std::filesystem::temp_directory_path() / ("arl_config_test_" + std::to_string(::getpid()) +
                                                   "_" + std::to_string(counter_++) + ".textproto"))
            .string();
    std::ofstream out(path_);
    out << text;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

TEST(ConfigTest, ParsesValidText) {
  const pb::ExperimentConfig c = parseConfig(
      "seed: 7\n"
      "total_rollouts: 300\n"
      "acquisition: EI\n"
      "task { via_point { via_points: 2 outcome: VIA_POSITION } }\n"
      "query { lambda: 2.5 budget: 12 }\n",
      "cfg");
  EXPECT_EQ(c.seed(), 7u);
  EXPECT_EQ(c.total_rollouts(), 300u);
  EXPECT_EQ(c.acquisition(), pb::EI);
  EXPECT_TRUE(c.task().has_via_point());
  EXPECT_EQ(c.task().via_point().via_points(), 2u);
  EXPECT_EQ(c.query().lambda(), 2.5);
  EXPECT_EQ(c.query().budget(), 12u);
  EXPECT_NO_THROW(validateConfig(c));
}

TEST(ConfigTest, SyntaxErrorNamesSourceLineAndColumn) {
  // Line 3, "policy_search { epsilon: abc }": 'abc' starts at column 26 (counting from 1).
  const std::string text =
      "seed: 3\n"
      "total_rollouts: 100\n"
      "policy_search { epsilon: abc }\n";
  const std::string e = errorOf([&] { parseConfig(text, "cfg"); });
  EXPECT_EQ(e.rfind("cfg:3:26:", 0), 0u) << e;
}

TEST(ConfigTest, ErrorOnFirstLineIsLineOne) {
  const std::string e = errorOf([] { parseConfig("seed: -4\n", "first.cfg"); });
  EXPECT_EQ(e.rfind("first.cfg:1:", 0), 0u) << e;
}

TEST(ConfigTest, UnknownFieldIsReported) {
  const std::string e = errorOf([] { parseConfig("seed: 1\n\n  bogus_field: 2\n", "my.cfg"); });
  EXPECT_NE(e.find("my.cfg:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("bogus_field"), std::string::npos) << e;
  const std::string nested = errorOf([] { parseConfig("query {\n  lamda: 2\n}\n", "nested.cfg"); });
  EXPECT_NE(nested.find("nested.cfg:2:"), std::string::npos) << nested;
  EXPECT_NE(nested.find("lamda"), std::string::npos) << nested;
}

TEST(ConfigTest, UnclosedBraceIsAnError) {
  const std::string e = errorOf([] { parseConfig("query {\n  lambda: 2\n", "open.cfg"); });
  EXPECT_EQ(e.rfind("open.cfg:", 0), 0u) << e;
}

TEST(ConfigTest, DefaultsAreValid) {
  const pb::ExperimentConfig c = parseConfig("", "empty");
  EXPECT_NO_THROW(validateConfig(c));
  EXPECT_EQ(c.total_rollouts(), 800u);
  EXPECT_EQ(c.acquisition(), pb::PI);
  EXPECT_EQ(c.expert().noise_std(), 20.0);
}

TEST(ConfigTest, ValidationNamesTheField) {
  struct Case {
    const char* text;
    const char* field;
  };
  const Case cases[] = {
      {"policy_search { epsilon: -1 }", "policy_search.epsilon"},
      {"policy_search { rollouts_per_iteration: 1 }", "policy_search.rollouts_per_iteration"},
      {"total_rollouts: 10 policy_search { rollouts_per_iteration: 20 }",
       "policy_search.rollouts_per_iteration"},
      {"total_rollouts: 0", "total_rollouts"},
      {"policy_search { initial_std: 0 }", "policy_search.initial_std"},
      {"reward_model { noise_std: 0 }", "reward_model.noise_std"},
      {"reward_model { length_scale: -2 }", "reward_model.length_scale"},
      {"reward_model { local_length_scale: -1 }", "reward_model.local_length_scale"},
      {"reward_model { local_length_scale: inf }", "reward_model.local_length_scale"},
      {"reward_model { min_noise_std: 50 max_noise_std: 10 }", "reward_model.min_noise_std"},
      {"query { lambda: -0.5 }", "query.lambda"},
      {"query { weight_threshold: -1 }", "query.weight_threshold"},
      {"query { epd_threshold: -0.1 }", "query.epd_threshold"},
      {"query { ucb_delta: 1.5 }", "query.ucb_delta"},
      {"query { hedge_eta: 0 }", "query.hedge_eta"},
      {"expert { noise_std: -1 }", "expert.noise_std"},
      {"task { five_link { target: 1 } }", "task.five_link.target"},
      {"task { five_link { links: 3 start: [0, 0] } }", "task.five_link.start"},
      {"task { five_link { via_time: 2 } }", "task.five_link.via_time"},
      {"task { via_point { via_points: 3 } }", "task.via_point.via_points"},
      {"task { via_point { points: [0.1, 0.2, 0.3] times: [0.5] } }", "task.via_point.points"},
      {"task { via_point { points: [0.1, 0.2] } }", "task.via_point.times"},
  };
  for (const Case& c : cases) {
    const pb::ExperimentConfig config = parseConfig(c.text, "case");
    const std::string e = errorOf([&] { validateConfig(config); });
    EXPECT_NE(e.find(std::string("'") + c.field + "'"), std::string::npos) << c.text << " -> " << e;
  }
}

TEST(ConfigTest, LoadConfigMergesFragmentsInOrderOverTheFile) {
  const TempFile file(
      "seed: 7\n"
      "total_rollouts: 300\n"
      "query { lambda: 2 }\n"
      "task { via_point { via_points: 2 } }\n");
  const pb::ExperimentConfig c =
      loadConfig(file.path(), {"seed: 9", "query { budget: 4 }", "seed: 11", "acquisition: UCB"});
  EXPECT_EQ(c.seed(), 11u);             // the last fragment wins
  EXPECT_EQ(c.total_rollouts(), 300u);  // from the file
  EXPECT_EQ(c.query().lambda(), 2.0);   // from the file: the fragment merged into `query`...
  EXPECT_EQ(c.query().budget(), 4u);    // ...and added budget
  EXPECT_EQ(c.acquisition(), pb::UCB);
  EXPECT_EQ(c.task().via_point().via_points(), 2u);

  // Order matters: the same fragments reversed leave seed 9.
  const pb::ExperimentConfig r = loadConfig(file.path(), {"seed: 11", "seed: 9"});
  EXPECT_EQ(r.seed(), 9u);
  // No file: fragments over the built-in defaults.
  const pb::ExperimentConfig d = loadConfig("", {"total_rollouts: 40"});
  EXPECT_EQ(d.total_rollouts(), 40u);
  EXPECT_EQ(d.seed(), 1u);
}

TEST(ConfigTest, FragmentReplacesRepeatedFieldsOfTheFile) {
  // `--set` overrides: a fragment that gives a repeated field must replace the file's values,
  // not append to them. Appending turns one via point into two here, silently (4 coordinates
  // and 2 times pass validation).
  const TempFile file("task { via_point { points: [0.2, 0.3] times: [0.4] } }\n");
  const pb::ExperimentConfig c =
      loadConfig(file.path(), {"task { via_point { points: [0.6, 0.7] times: [0.5] } }"});
  ASSERT_EQ(c.task().via_point().points_size(), 2);
  EXPECT_EQ(c.task().via_point().points(0), 0.6);
  EXPECT_EQ(c.task().via_point().points(1), 0.7);
  ASSERT_EQ(c.task().via_point().times_size(), 1);
  EXPECT_EQ(c.task().via_point().times(0), 0.5);
  EXPECT_EQ(makeTask(c.task())->outcomeDim(), 1);
  // The same for the five-link target: today this fails validation with 4 target values.
  const TempFile arm("task { five_link { target: [1, 2] } }\n");
  EXPECT_NO_THROW(loadConfig(arm.path(), {"task { five_link { target: [3, 4] } }"}));
}

TEST(ConfigTest, LoadConfigValidatesTheMergedResult) {
  const TempFile file("policy_search { epsilon: 0.5 }\n");
  const std::string e =
      errorOf([&] { loadConfig(file.path(), {"policy_search { epsilon: -1 }"}); });
  EXPECT_NE(e.find("'policy_search.epsilon'"), std::string::npos) << e;
}

TEST(ConfigTest, BadFragmentErrorNamesTheFragment) {
  const TempFile file("seed: 2\n");
  const std::string e = errorOf([&] {
    loadConfig(file.path(), {"seed: 3", "query { lambda: x }"});
  });
  EXPECT_NE(e.find("query { lambda: x }"), std::string::npos) << e;
  EXPECT_NE(e.find("#2"), std::string::npos) << e;         // the second fragment
  EXPECT_EQ(e.find(file.path()), std::string::npos) << e;  // not blamed on the file
}

TEST(ConfigTest, BadFileErrorNamesTheFileAndLine) {
  const TempFile file("seed: 2\ntotal_rollouts: many\n");
  const std::string e = errorOf([&] { loadConfig(file.path(), {}); });
  EXPECT_EQ(e.rfind(file.path() + ":2:", 0), 0u) << e;
  const std::string missing = errorOf([] { loadConfig("/nonexistent/arl/config.textproto", {}); });
  EXPECT_NE(missing.find("/nonexistent/arl/config.textproto"), std::string::npos) << missing;
}

TEST(ConfigTest, MakeTaskBuildsTheConfiguredTask) {
  const auto five = makeTask(parseConfig("", "c").task());  // five-link is the default
  EXPECT_EQ(five->name(), "five_link");
  EXPECT_EQ(five->outcomeDim(), 5);
  EXPECT_EQ(five->parameterDim(), 100);
  const auto* fl = dynamic_cast<const FiveLinkTask*>(five.get());
  ASSERT_NE(fl, nullptr);
  EXPECT_EQ(fl->options().target, Eigen::Vector2d(4.0, 2.5));

  const auto custom = makeTask(
      parseConfig("task { five_link { links: 3 target: [1.5, -0.5] basis_functions: 8 } }", "c")
          .task());
  EXPECT_EQ(custom->outcomeDim(), 3);
  EXPECT_EQ(custom->parameterDim(), 24);
  EXPECT_EQ(dynamic_cast<const FiveLinkTask&>(*custom).options().target,
            Eigen::Vector2d(1.5, -0.5));

  const auto via = makeTask(
      parseConfig("task { via_point { via_points: 2 outcome: VIA_POSITION } }", "c").task());
  EXPECT_EQ(via->name(), "via_point");
  EXPECT_EQ(via->outcomeDim(), 4);
  EXPECT_EQ(via->parameterDim(), 20);

  const auto given = makeTask(
      parseConfig(
          "task { via_point { points: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6] times: [0.2, 0.5, 0.8] } }",
          "c")
          .task());
  EXPECT_EQ(given->outcomeDim(), 3);
  const auto& vo = dynamic_cast<const ViaPointTask&>(*given).options();
  ASSERT_EQ(vo.points.size(), 3u);
  EXPECT_EQ(vo.points[2], Eigen::Vector2d(0.5, 0.6));
  EXPECT_EQ(vo.times[1], 0.5);
}

TEST(ConfigTest, ToExperimentOptionsCopiesEveryGroup) {
  const pb::ExperimentConfig c = parseConfig(
      "seed: 5 total_rollouts: 120 acquisition: HEDGE\n"
      "task { via_point { via_points: 2 } }\n"
      "policy_search { epsilon: 0.7 rollouts_per_iteration: 12 reuse_iterations: 3\n"
      "  initial_std: 0.4 initial_mean_std: 0.2 min_std: 0.01 covariance: FULL bounded_step: true "
      "}\n"
      "reward_model { signal_std: 50 length_scale: 0.3 noise_std: 7 per_dimension_length_scales: "
      "true\n"
      "  fit_hyperparameters: false fit_after_ratings: 4 restarts: 2 min_noise_std: 2\n"
      "  max_noise_std: 80 min_length_scale: 0.05 max_length_scale: 9 min_signal_std: 3\n"
      "  max_signal_std: 900 prior_mean: DATA_MEAN rating_scale: 1 hyperprior: false\n"
      "  signal_log_sd: 0.7 length_log_sd: 0.8 noise_log_sd: 0.9 outcome_scale: OUTCOME_SPREAD }\n"
      "query { lambda: 1.5 budget: 9 sparse: false xi: 0.2 ucb_v: 2 ucb_delta: 0.3 hedge_eta: "
      "0.05\n"
      "  incumbent: BEST_MEAN initial_ratings: 2 max_per_iteration: 3 budget_iterations: 4 }\n",
      "c");
  ASSERT_NO_THROW(validateConfig(c));
  const ExperimentOptions o = toExperimentOptions(c);
  EXPECT_EQ(o.seed, 5u);
  EXPECT_EQ(o.total_rollouts, 120);
  EXPECT_FALSE(o.vanilla);
  EXPECT_EQ(o.policy_search.rollouts_per_iteration, 12);
  EXPECT_EQ(o.policy_search.reuse_iterations, 3);
  EXPECT_EQ(o.reps.epsilon, 0.7);
  EXPECT_FALSE(o.reps.diagonal_covariance);
  EXPECT_EQ(o.reps.min_std, 0.01);
  EXPECT_TRUE(o.reps.bounded_step);
  EXPECT_EQ(o.initial_std, 0.4);
  EXPECT_EQ(o.initial_mean_std, 0.2);
  EXPECT_EQ(o.hyperparameters.signal_std, 50.0);
  EXPECT_EQ(o.hyperparameters.noise_std, 7.0);
  EXPECT_EQ(o.hyperparameters.length_scales, Eigen::Vector2d(0.3, 0.3));  // one per outcome dim
  EXPECT_EQ(o.prior_mean, PriorMean::kDataMean);
  EXPECT_EQ(o.function.kind, AcquisitionKind::kHedge);
  EXPECT_EQ(o.function.xi, 0.2);
  EXPECT_EQ(o.function.ucb_v, 2.0);
  EXPECT_EQ(o.function.ucb_delta, 0.3);
  EXPECT_EQ(o.function.hedge_eta, 0.05);
  EXPECT_EQ(o.acquisition.lambda, 1.5);
  EXPECT_EQ(o.acquisition.budget, 9);
  EXPECT_FALSE(o.acquisition.sparse);
  EXPECT_EQ(o.acquisition.max_per_iteration, 3);
  EXPECT_EQ(o.acquisition.initial_ratings, 2);
  EXPECT_EQ(o.acquisition.budget_iterations, 4);
  EXPECT_EQ(o.acquisition.incumbent, IncumbentRule::kBestMean);
  EXPECT_FALSE(o.acquisition.fit_hyperparameters);
  EXPECT_EQ(o.acquisition.fit_after_ratings, 4);
  EXPECT_EQ(o.acquisition.restarts, 2);
  EXPECT_EQ(o.acquisition.bounds.min_noise_std, 2.0);
  EXPECT_EQ(o.acquisition.bounds.max_noise_std, 80.0);
  EXPECT_EQ(o.acquisition.bounds.min_length_scale, 0.05);
  EXPECT_EQ(o.acquisition.bounds.max_length_scale, 9.0);
  EXPECT_EQ(o.acquisition.bounds.min_signal_std, 3.0);
  EXPECT_EQ(o.acquisition.bounds.max_signal_std, 900.0);
  EXPECT_FALSE(o.acquisition.prior.enabled);
  EXPECT_EQ(o.acquisition.prior.signal_std, 50.0);  // the prior's medians are the initial theta
  EXPECT_EQ(o.acquisition.prior.length_scale, 0.3);
  EXPECT_EQ(o.acquisition.prior.noise_std, 7.0);
  EXPECT_EQ(o.acquisition.prior.signal_log_sd, 0.7);
  EXPECT_EQ(o.acquisition.prior.length_log_sd, 0.8);
  EXPECT_EQ(o.acquisition.prior.noise_log_sd, 0.9);
  EXPECT_EQ(o.acquisition.outcome_scaling, OutcomeScaling::kSpread);

  EXPECT_EQ(taskName(c), "via_point_2_distance");
  EXPECT_EQ(acquisitionName(c), "HEDGE");

  // The isotropic default and the other acquisition kinds.
  const ExperimentOptions d = toExperimentOptions(parseConfig("acquisition: VANILLA", "c"));
  EXPECT_TRUE(d.vanilla);
  EXPECT_EQ(d.hyperparameters.length_scales.size(), 1);
  EXPECT_EQ(toExperimentOptions(parseConfig("acquisition: EI", "c")).function.kind,
            AcquisitionKind::kEI);
  EXPECT_EQ(toExperimentOptions(parseConfig("acquisition: UCB", "c")).function.kind,
            AcquisitionKind::kUCB);
  EXPECT_EQ(toExperimentOptions(parseConfig("", "c")).function.kind, AcquisitionKind::kPI);
  EXPECT_EQ(taskName(parseConfig("", "c")), "five_link");
}

// The rules on the policy update mirror the policy search's epsilon and take their thresholds.
TEST(ConfigTest, UpdateRules) {
  const ExperimentOptions r =
      toExperimentOptions(parseConfig("acquisition: WEIGHT_UNCERTAINTY policy_search { epsilon: "
                                      "0.7 } query { weight_threshold: 0.2 }",
                                      "c"));
  EXPECT_EQ(r.function.kind, AcquisitionKind::kWeightUncertainty);
  EXPECT_EQ(r.function.reps_epsilon, 0.7);
  EXPECT_EQ(r.function.weight_threshold, 0.2);
  const ExperimentOptions e =
      toExperimentOptions(parseConfig("acquisition: EPD query { epd_threshold: 0.3 }", "c"));
  EXPECT_EQ(e.function.kind, AcquisitionKind::kEpd);
  EXPECT_EQ(e.function.epd_threshold, 0.3);
  EXPECT_TRUE(std::isinf(
      toExperimentOptions(parseConfig("acquisition: EPD query { no_queries: true }", "c"))
          .function.epd_threshold));
}

// The cap on the length scale at the iteration's spread: off by default, in outcome-scale units.
TEST(ConfigTest, LocalLengthScale) {
  EXPECT_EQ(toExperimentOptions(parseConfig("", "c")).acquisition.local_length_scale, 0.0);
  EXPECT_EQ(toExperimentOptions(parseConfig("reward_model { local_length_scale: 3 }", "c"))
                .acquisition.local_length_scale,
            3.0);
}

TEST(ConfigTest, RewardConstantsAreInUnitsOfTheRatingScale) {
  // The default recipe on the five-link task: the task's scale is 1000.
  const ExperimentOptions d = toExperimentOptions(parseConfig("", "c"));
  EXPECT_DOUBLE_EQ(d.hyperparameters.signal_std, 500.0);
  EXPECT_DOUBLE_EQ(d.hyperparameters.noise_std, 20.0);
  EXPECT_DOUBLE_EQ(d.function.xi, 10.0);
  EXPECT_DOUBLE_EQ(d.function.hedge_eta, 0.01);
  EXPECT_DOUBLE_EQ(d.acquisition.bounds.max_noise_std, 1000.0);
  EXPECT_DOUBLE_EQ(d.acquisition.bounds.min_signal_std, 1.0);
  EXPECT_DOUBLE_EQ(d.hyperparameters.length_scales[0], 1.0);  // outcome units: not scaled
  EXPECT_TRUE(d.acquisition.prior.enabled);
  EXPECT_EQ(d.acquisition.outcome_scaling, OutcomeScaling::kRange);
  EXPECT_DOUBLE_EQ(d.acquisition.prior.signal_std, 500.0);
  EXPECT_DOUBLE_EQ(d.acquisition.prior.noise_std, 20.0);
  // An explicit scale replaces the task's.
  const ExperimentOptions s = toExperimentOptions(
      parseConfig("reward_model { rating_scale: 2 signal_std: 3 noise_std: 0.25 }\n"
                  "query { xi: 0.5 hedge_eta: 4 }",
                  "c"));
  EXPECT_DOUBLE_EQ(s.hyperparameters.signal_std, 6.0);
  EXPECT_DOUBLE_EQ(s.hyperparameters.noise_std, 0.5);
  EXPECT_DOUBLE_EQ(s.function.xi, 1.0);
  EXPECT_DOUBLE_EQ(s.function.hedge_eta, 2.0);
}

TEST(ConfigTest, RejectsNonFiniteValuesInEveryNumericField) {
  // A NaN fails every comparison, so range checks alone let it through; an Inf reaches ODE.
  const char* fragments[] = {
      "query { xi: nan }",
      "query { lambda: inf }",
      "task { five_link { link_length: inf } }",
      "task { five_link { target: [1, nan] } }",
      "task { via_point { points: [0.5, -inf] times: [0.5] } }",
      "reward_model { signal_std: nan }",
      "policy_search { epsilon: nan }",
      "expert { noise_std: inf }",
  };
  for (const char* f : fragments) {
    try {
      loadConfig("", {f});
      ADD_FAILURE() << "accepted " << f;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << f << ": " << e.what();
    }
  }
  // The message names the field, with its path and index.
  try {
    loadConfig("", {"task { five_link { target: [1, nan] } }"});
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.five_link.target[1]"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace arl
