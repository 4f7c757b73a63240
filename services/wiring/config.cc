#include "services/wiring/config.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include "services/wiring/prior_ratings.h"
#include "sim/task_registry.h"

namespace arl {
namespace {

class Collector final : public google::protobuf::io::ErrorCollector {
 public:
  explicit Collector(std::string source) : source_(std::move(source)) {}
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    // The parser counts from zero; editors count from one.
    if (errors_.empty()) {
      errors_ = source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
                message;
    }
  }
  void AddWarning(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  const std::string& errors() const { return errors_; }

 private:
  std::string source_;
  std::string errors_;
};

void parseInto(const std::string& text, const std::string& source, pb::ExperimentConfig* config) {
  google::protobuf::TextFormat::Parser parser;
  Collector collector(source);
  parser.RecordErrorsTo(&collector);
  if (!parser.ParseFromString(text, config)) {
    throw ConfigError(collector.errors().empty() ? source + ": invalid configuration"
                                                 : collector.errors());
  }
}

// A fragment's repeated fields replace the ones below it (protobuf's merge would append, so
// `--set 'task { five_link { target: [1, 2] } }'` would make a four-value target).
void clearRepeatedSetIn(const google::protobuf::Message& fragment,
                        google::protobuf::Message* config) {
  const google::protobuf::Reflection* from = fragment.GetReflection();
  const google::protobuf::Reflection* to = config->GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  from->ListFields(fragment, &fields);
  for (const google::protobuf::FieldDescriptor* f : fields) {
    if (f->is_repeated()) {
      to->ClearField(config, f);
    } else if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE &&
               to->HasField(*config, f)) {
      clearRepeatedSetIn(from->GetMessage(fragment, f), to->MutableMessage(config, f));
    }
  }
}

void merge(const std::string& text, const std::string& source, pb::ExperimentConfig* config) {
  pb::ExperimentConfig fragment;
  parseInto(text, source, &fragment);
  clearRepeatedSetIn(fragment, config);
  config->MergeFrom(fragment);
}

void require(bool ok, const std::string& field, const std::string& why) {
  requireField(ok, field, why);
}

}  // namespace

pb::ExperimentConfig parseConfig(const std::string& text, const std::string& source) {
  pb::ExperimentConfig config;
  parseInto(text, source, &config);
  return config;
}

pb::ExperimentConfig loadConfig(const std::string& path,
                                const std::vector<std::string>& fragments) {
  pb::ExperimentConfig config;
  if (!path.empty()) {
    std::ifstream in(path);
    if (!in) throw ConfigError(path + ": cannot open the configuration file");
    std::stringstream text;
    text << in.rdbuf();
    parseInto(text.str(), path, &config);
  }
  for (std::size_t i = 0; i < fragments.size(); ++i) {
    merge(fragments[i], "--set #" + std::to_string(i + 1) + " '" + fragments[i] + "'", &config);
  }
  validateConfig(config);
  return config;
}

namespace {

// Every floating-point field, set or defaulted, at any depth: a NaN compares false with every
// bound below and would run silently; an Inf reaches ODE or NLopt and aborts there.
void requireFinite(const google::protobuf::Message& m, const std::string& prefix) {
  const google::protobuf::Descriptor* d = m.GetDescriptor();
  const google::protobuf::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* f = d->field(i);
    const std::string name = prefix + f->name();
    using FD = google::protobuf::FieldDescriptor;
    if (f->cpp_type() == FD::CPPTYPE_DOUBLE || f->cpp_type() == FD::CPPTYPE_FLOAT) {
      auto value = [&](int k) {
        if (f->cpp_type() == FD::CPPTYPE_FLOAT) {
          return static_cast<double>(k < 0 ? r->GetFloat(m, f) : r->GetRepeatedFloat(m, f, k));
        }
        return k < 0 ? r->GetDouble(m, f) : r->GetRepeatedDouble(m, f, k);
      };
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(m, f); ++k) {
          require(std::isfinite(value(k)), name + "[" + std::to_string(k) + "]",
                  "must be a finite number, got " + std::to_string(value(k)));
        }
      } else {
        require(std::isfinite(value(-1)), name,
                "must be a finite number, got " + std::to_string(value(-1)));
      }
    } else if (f->cpp_type() == FD::CPPTYPE_MESSAGE && !f->is_repeated() && r->HasField(m, f)) {
      requireFinite(r->GetMessage(m, f), name + ".");
    }
  }
}

}  // namespace

void validateConfig(const pb::ExperimentConfig& c) {
  requireFinite(c, "");
  require(c.total_rollouts() > 0, "total_rollouts", "must be > 0");
  const auto& ps = c.policy_search();
  require(ps.rollouts_per_iteration() >= 2, "policy_search.rollouts_per_iteration", "must be >= 2");
  require(ps.rollouts_per_iteration() <= c.total_rollouts(), "policy_search.rollouts_per_iteration",
          "must not exceed total_rollouts");
  require(ps.reuse_iterations() >= 1, "policy_search.reuse_iterations", "must be >= 1");
  require(ps.epsilon() > 0.0, "policy_search.epsilon", "must be > 0");
  require(ps.initial_std() > 0.0, "policy_search.initial_std", "must be > 0");
  require(ps.initial_mean_std() >= 0.0, "policy_search.initial_mean_std", "must be >= 0");
  require(ps.min_std() > 0.0, "policy_search.min_std", "must be > 0");
  const auto& rm = c.reward_model();
  require(rm.signal_std() > 0.0, "reward_model.signal_std", "must be > 0");
  require(rm.length_scale() > 0.0, "reward_model.length_scale", "must be > 0");
  require(rm.noise_std() > 0.0, "reward_model.noise_std", "must be > 0");
  require(rm.min_noise_std() > 0.0 && rm.min_noise_std() < rm.max_noise_std(),
          "reward_model.min_noise_std", "must be > 0 and below max_noise_std");
  require(rm.min_length_scale() > 0.0 && rm.min_length_scale() < rm.max_length_scale(),
          "reward_model.min_length_scale", "must be > 0 and below max_length_scale");
  require(rm.min_signal_std() > 0.0 && rm.min_signal_std() < rm.max_signal_std(),
          "reward_model.min_signal_std", "must be > 0 and below max_signal_std");
  require(rm.signal_log_sd() > 0.0, "reward_model.signal_log_sd", "must be > 0");
  require(rm.length_log_sd() > 0.0, "reward_model.length_log_sd", "must be > 0");
  require(rm.noise_log_sd() > 0.0, "reward_model.noise_log_sd", "must be > 0");
  require(rm.local_length_scale() >= 0.0 && std::isfinite(rm.local_length_scale()),
          "reward_model.local_length_scale", "must be >= 0 (0: off) and finite");
  require(rm.rating_scale() >= 0.0, "reward_model.rating_scale", "must be >= 0 (0: the task's)");
  const auto& q = c.query();
  require(q.lambda() >= 0.0, "query.lambda", "must be >= 0");
  require(q.weight_threshold() >= 0.0, "query.weight_threshold", "must be >= 0");
  require(q.epd_threshold() >= 0.0, "query.epd_threshold", "must be >= 0");
  require(q.ucb_v() > 0.0, "query.ucb_v", "must be > 0");
  require(q.ucb_delta() > 0.0 && q.ucb_delta() < 1.0, "query.ucb_delta", "must be in (0, 1)");
  require(q.hedge_eta() > 0.0, "query.hedge_eta", "must be > 0");
  require(q.scale_min() < q.scale_max(), "query.scale_min", "must be below query.scale_max");
  require(c.expert().noise_std() >= 0.0, "expert.noise_std", "must be >= 0");
  const TaskKind& kind = taskKind(c.task());
  kind.validate(c);
  require(!c.expert().has_hand_coded_total_force() || kind.handCodedReward(c),
          "expert.hand_coded_total_force",
          "applies to a task with a hand-coded reward, not to " + kind.name(c.task()));
}

std::unique_ptr<Task> makeTask(const pb::TaskConfig& t) { return taskKind(t).make(t); }

std::string taskName(const pb::ExperimentConfig& c) { return taskKind(c.task()).name(c.task()); }

std::string taskConfigText(const pb::TaskConfig& task) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(task, &text);
  return text;
}

pb::TaskConfig parseTaskConfig(const std::string& text) {
  pb::TaskConfig task;
  google::protobuf::TextFormat::Parser parser;
  Collector collector("task_config");
  parser.RecordErrorsTo(&collector);
  if (!parser.ParseFromString(text, &task)) throw ConfigError(collector.errors());
  pb::ExperimentConfig check;
  *check.mutable_task() = task;
  validateConfig(check);
  return task;
}

pb::ExperimentConfig loadServiceConfig(const ServiceOptions& options) {
  validateExperimentId(options.experiment);
  return loadConfig(options.config, options.sets);
}

std::string acquisitionName(const pb::ExperimentConfig& c) {
  return pb::AcquisitionKind_Name(c.acquisition());
}

ExperimentOptions toExperimentOptions(const pb::ExperimentConfig& c) {
  ExperimentOptions o;
  o.seed = c.seed();
  o.total_rollouts = static_cast<int>(c.total_rollouts());
  o.vanilla = c.acquisition() == pb::VANILLA;
  const auto& ps = c.policy_search();
  o.policy_search.rollouts_per_iteration = static_cast<int>(ps.rollouts_per_iteration());
  o.policy_search.reuse_iterations = static_cast<int>(ps.reuse_iterations());
  o.reps.epsilon = ps.epsilon();
  o.reps.diagonal_covariance = ps.covariance() == pb::DIAGONAL;
  o.reps.min_std = ps.min_std();
  o.reps.bounded_step = ps.bounded_step();
  o.initial_std = ps.initial_std();
  o.initial_mean_std = ps.initial_mean_std();

  const auto& rm = c.reward_model();
  const std::unique_ptr<Task> task = makeTask(c.task());
  const int outcome_dim = task->outcomeDim();
  // Reward-valued constants are given in units of the rating scale (arl.proto, RewardModelConfig).
  const double scale = rm.rating_scale() > 0.0 ? rm.rating_scale() : task->ratingScale();
  o.hyperparameters.signal_std = scale * rm.signal_std();
  o.hyperparameters.noise_std = scale * rm.noise_std();
  o.hyperparameters.length_scales = Eigen::VectorXd::Constant(
      rm.per_dimension_length_scales() ? outcome_dim : 1, rm.length_scale());
  o.prior_mean = rm.prior_mean() == pb::DATA_MEAN ? PriorMean::kDataMean : PriorMean::kZero;
  o.kernel = rm.kernel() == pb::MATERN_52 ? KernelKind::kMatern52 : KernelKind::kSquaredExponential;

  const auto& q = c.query();
  switch (c.acquisition()) {
    case pb::EI:
      o.function.kind = AcquisitionKind::kEI;
      break;
    case pb::UCB:
      o.function.kind = AcquisitionKind::kUCB;
      break;
    case pb::HEDGE:
      o.function.kind = AcquisitionKind::kHedge;
      break;
    case pb::WEIGHT_UNCERTAINTY:
      o.function.kind = AcquisitionKind::kWeightUncertainty;
      break;
    case pb::EPD:
      o.function.kind = AcquisitionKind::kEpd;
      break;
    default:
      o.function.kind = AcquisitionKind::kPI;
      break;
  }
  o.function.xi = scale * q.xi();
  o.function.ucb_v = q.ucb_v();
  o.function.ucb_delta = q.ucb_delta();
  o.function.hedge_eta = q.hedge_eta() / scale;
  o.function.hedge_update_all = q.hedge_update_all();
  o.function.reps_epsilon = ps.epsilon();
  o.function.weight_threshold = q.weight_threshold();
  o.function.epd_threshold = q.epd_threshold();

  AcquisitionOptions& a = o.acquisition;
  a.lambda = q.lambda();
  a.predictive_threshold = q.predictive_threshold();
  a.budget = static_cast<int>(q.budget());
  a.sparse = q.sparse();
  a.max_per_iteration = static_cast<int>(q.max_per_iteration());
  a.initial_ratings = static_cast<int>(q.initial_ratings());
  a.budget_iterations = static_cast<int>(q.budget_iterations());
  a.incumbent =
      q.incumbent() == pb::BEST_MEAN ? IncumbentRule::kBestMean : IncumbentRule::kBestRating;
  a.fit_hyperparameters = rm.fit_hyperparameters();
  a.fit_after_ratings = static_cast<int>(rm.fit_after_ratings());
  a.restarts = static_cast<int>(rm.restarts());
  a.bounds.min_signal_std = scale * rm.min_signal_std();
  a.bounds.max_signal_std = scale * rm.max_signal_std();
  a.bounds.min_length_scale = rm.min_length_scale();
  a.bounds.max_length_scale = rm.max_length_scale();
  a.bounds.min_noise_std = scale * rm.min_noise_std();
  a.bounds.max_noise_std = scale * rm.max_noise_std();
  a.local_length_scale = rm.local_length_scale();
  a.prior.enabled = rm.hyperprior();
  a.prior.signal_std = o.hyperparameters.signal_std;
  a.prior.signal_log_sd = rm.signal_log_sd();
  a.prior.length_scale = rm.length_scale();
  a.prior.length_log_sd = rm.length_log_sd();
  a.prior.noise_std = o.hyperparameters.noise_std;
  a.prior.noise_log_sd = rm.noise_log_sd();
  switch (rm.outcome_scale()) {
    case pb::OUTCOME_RANGE:
      a.outcome_scaling = OutcomeScaling::kRange;
      break;
    case pb::OUTCOME_SPREAD:
      a.outcome_scaling = OutcomeScaling::kSpread;
      break;
    default:
      a.outcome_scaling = OutcomeScaling::kNone;
      break;
  }
  if (q.no_queries()) {  // the threshold is never passed and nothing is forced
    a.lambda = std::numeric_limits<double>::infinity();
    o.function.weight_threshold = o.function.epd_threshold = a.lambda;
    a.initial_ratings = 0;
  }
  if (rm.has_prior_ratings()) o.prior_ratings = readPriorRatings(rm.prior_ratings(), outcome_dim);
  return o;
}

}  // namespace arl
