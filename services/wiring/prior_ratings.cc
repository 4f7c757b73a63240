#include "services/wiring/prior_ratings.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "services/wiring/config.h"

namespace arl {

std::vector<PriorRating> readPriorRatings(const std::string& path, int outcome_dim) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the prior ratings file");
  std::vector<PriorRating> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(where + "not JSON (" + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("outcome") || !j["outcome"].is_array() ||
        !j.contains("rating") || !j["rating"].is_number()) {
      throw ConfigError(where + "needs \"outcome\": [numbers] and \"rating\": number");
    }
    const auto& o = j["outcome"];
    if (static_cast<int>(o.size()) != outcome_dim) {
      throw ConfigError(where + "the outcome has " + std::to_string(o.size()) +
                        " values, the task's " + std::to_string(outcome_dim));
    }
    PriorRating r;
    r.outcome.resize(outcome_dim);
    for (int i = 0; i < outcome_dim; ++i) {
      if (!o[static_cast<std::size_t>(i)].is_number()) {
        throw ConfigError(where + "outcome value " + std::to_string(i) + " is not a number");
      }
      r.outcome[i] = o[static_cast<std::size_t>(i)].get<double>();
    }
    r.rating = j["rating"].get<double>();
    if (!r.outcome.allFinite() || !std::isfinite(r.rating)) {
      throw ConfigError(where + "a value is not finite");
    }
    out.push_back(std::move(r));
  }
  if (out.empty()) throw ConfigError(path + ": holds no ratings");
  return out;
}

void writeRatingsJsonl(const std::string& path, const std::vector<Query>& queries,
                       const std::vector<RatingProvenance>& provenance) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Query& q = queries[i];
    const std::string expert_id = i < provenance.size() && !provenance[i].expert_id.empty()
                                      ? provenance[i].expert_id
                                      : kProgrammedExpertId;
    // nlohmann prints doubles with enough digits to read back the same value.
    const nlohmann::json j = {
        {"episode_id", q.episode_id},
        {"iteration", q.iteration},
        {"expert_id", expert_id},
        {"outcome", std::vector<double>(q.outcome.data(), q.outcome.data() + q.outcome.size())},
        {"rating", q.rating}};
    out << j.dump() << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace arl
