#include "clients/arl/store_commands.h"

#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "services/wiring/config.h"
#include "services/wiring/report.h"
#include "services/store/experiment_store.h"

namespace arl {
namespace {

store::ExperimentStore openExisting(const std::string& file) {
  store::StoreOptions existing;
  existing.existing = true;
  return store::ExperimentStore(file, existing);
}

// summary.json without what depends on the machine.
nlohmann::json comparable(nlohmann::json summary) {
  summary.erase("wall_seconds");
  return summary;
}

}  // namespace

std::string findStoreFile(const std::string& dir) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(dir)) return dir;
  for (const fs::path& p : {fs::path(dir) / "store", fs::path(dir)}) {
    if (fs::exists(store::storeFile(p.string()))) return store::storeFile(p.string());
  }
  throw ConfigError(dir + ": no experiment store (" + store::storeFile(dir + "/store") + ")");
}

int runExportCommand(const std::string& dir, const std::string& ratings_out) {
  store::ExperimentStore s = openExisting(findStoreFile(dir));
  const std::optional<store::ExperimentInfo> info = s.experiment();
  if (!info) throw ConfigError(dir + ": the store holds no experiment yet");
  std::ofstream out(ratings_out);
  if (!out) throw std::runtime_error(ratings_out + ": cannot open for writing");
  int n = 0, corrected = 0;
  const std::vector<store::StoredRating> all = s.ratings();
  // The standing version of each rating: the end of its chain of corrections (by rating id).
  std::map<std::int64_t, std::int64_t> root;  // rating id -> the rating the chain starts from
  std::map<std::int64_t, const store::StoredRating*> latest;  // by that first rating's id
  for (const store::StoredRating& r : all) {
    const auto up = root.find(r.amends_rating_id);
    root[r.rating_id] =
        store::isAmendmentKind(r.kind) && up != root.end() ? up->second : r.rating_id;
    latest[root[r.rating_id]] = &r;
  }
  for (const store::StoredRating& r : all) {
    if (store::isAmendmentKind(r.kind)) continue;  // exported as the rating they correct
    const store::StoredRating& now = *latest.at(r.rating_id);
    if (&now != &r) ++corrected;
    // "Can't judge" (at first, or corrected to it) and a rating taken back: no rating stands.
    if (now.kind != "rating" && now.kind != store::kAmendmentKind) continue;
    nlohmann::json line = {{"experiment_id", info->experiment_id},
                           {"outcome", r.outcome},
                           {"rating", now.rating},
                           {"episode_id", r.episode_id},
                           {"query_id", r.query_id},
                           {"rating_id", r.rating_id},
                           {"expert_id", r.expert_id},
                           {"client_kind", r.client_kind},
                           {"iteration", r.iteration},
                           {"unix_time_ns", r.received_unix_ns},
                           {"expert_ns", r.expert_ns}};
    if (&now != &r) {  // amended: the value that stands, and the one first given
      line["first_rating"] = r.rating;
      line["amended_by_rating_id"] = now.rating_id;
    }
    out << line.dump() << "\n";
    ++n;
  }
  out.close();
  if (!out) throw std::runtime_error(ratings_out + ": write failed");
  std::cerr << "[arl] exported " << n << " ratings of experiment " << info->experiment_id << " to "
            << ratings_out;
  if (corrected > 0) std::cerr << " (" << corrected << " corrected: their standing value)";
  std::cerr << "\n";
  return 0;
}

int runReplayCommand(const std::string& dir) {
  store::ExperimentStore s = openExisting(findStoreFile(dir));
  const std::optional<store::ExperimentInfo> info = s.experiment();
  if (!info) throw ConfigError(dir + ": the store holds no experiment yet");
  if (info->finished_unix_ns == 0) {
    throw ConfigError(dir + ": experiment " + info->experiment_id +
                      " is not finished (continue it with `arl run --resume`); replay checks a "
                      "finished experiment against its record");
  }
  const pb::ExperimentConfig config = parseConfig(info->config_text, dir + " (stored config)");
  const std::unique_ptr<Task> task = makeTask(config.task());
  const ExperimentOptions options = toExperimentOptions(config);

  std::map<std::uint64_t, Outcome> outcomes;
  for (const auto& [id, e] : s.episodes()) {
    outcomes[id] = Eigen::Map<const Eigen::VectorXd>(e.outcome().data(), e.outcome_size());
  }
  for (const auto& [id, r] : s.results()) {
    outcomes[id] = Eigen::Map<const Eigen::VectorXd>(r.outcome().data(), r.outcome_size());
  }
  // The answers in the order they were given, per episode (an episode whose rating was taken
  // back may be asked again), and the corrections at the iteration they took effect.
  std::map<std::uint64_t, std::deque<double>> ratings;
  std::vector<std::uint64_t> rated_order;
  std::map<int, std::vector<Amendment>> amendments;
  std::size_t corrections = 0;
  for (const store::StoredRating& r : s.ratings()) {
    if (store::isAmendmentKind(r.kind)) {
      amendments[static_cast<int>(r.applies_from_iteration)].push_back(
          Amendment{r.episode_id, r.rating, r.kind == store::kUndoKind});
      ++corrections;
      continue;
    }
    if (r.kind != "rating" && r.kind != store::kCantJudgeKind) continue;
    ratings[r.episode_id].push_back(r.rating);
    rated_order.push_back(r.episode_id);
  }
  const AmendmentSource amend = [&](int iteration) {
    const auto it = amendments.find(iteration);
    return it == amendments.end() ? std::vector<Amendment>{} : it->second;
  };
  int executed = 0;
  const RolloutExecutor execute = [&](const Episode& e) {
    Rollout r;
    const auto it = outcomes.find(e.id);
    if (it == outcomes.end()) {  // not stored (a store from the reward side only): simulate
      ++executed;
      return task->execute(e.omega, e.context, e.seed);
    }
    r.outcome = it->second;
    if (const std::optional<double> truth = task->groundTruth(r.outcome)) r.ground_truth = *truth;
    return r;
  };
  std::vector<std::uint64_t> asked;
  const RatingSource rate = [&](const Episode& e, const Rollout&) {
    const auto it = ratings.find(e.id);
    if (it == ratings.end() || it->second.empty()) {
      throw std::runtime_error("the replay asks the expert about episode " + std::to_string(e.id) +
                               ", which the store has no rating for: the store and this build's "
                               "algorithm disagree");
    }
    asked.push_back(e.id);
    const double r = it->second.front();
    it->second.pop_front();
    return r;
  };
  SeedRun run;
  run.seed = config.seed();
  try {
    run.result = runExperiment(*task, options, execute, rate, nullptr, amend);
  } catch (const std::runtime_error& e) {
    std::cout << "replay of " << info->experiment_id << ": DIFFERENT from the record: " << e.what()
              << "\n";
    return 1;
  }
  const nlohmann::json replayed =
      comparable(summarize(taskName(config), acquisitionName(config), {run}, 0.0));
  const nlohmann::json recorded = comparable(nlohmann::json::parse(info->summary_json));
  bool same = replayed == recorded;
  std::cout << "replay of " << info->experiment_id << ": " << rated_order.size()
            << " stored ratings, " << asked.size() << " asked by the replay";
  if (corrections > 0) std::cout << ", " << corrections << " amendment(s) applied";
  if (asked != rated_order) {
    same = false;
    std::cout << " (in another order or set than stored)";
  }
  if (executed > 0) std::cout << ", " << executed << " rollouts simulated (not stored)";
  std::cout << "; summary " << (replayed == recorded ? "identical to" : "DIFFERENT from")
            << " the record\n";
  if (replayed != recorded) {
    std::cout << "recorded: " << recorded.dump() << "\nreplayed: " << replayed.dump() << "\n";
  }
  return same ? 0 : 1;
}

}  // namespace arl
