#include "services/wiring/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <google/protobuf/text_format.h>

#include "services/wiring/config.h"
#include "services/wiring/prior_ratings.h"
#include "services/wiring/svg_plot.h"
#include "sim/task_registry.h"

namespace arl {
namespace {

std::ofstream openForWrite(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << std::setprecision(10);
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Rounds for JSON so that the file reads well; the value is still a pure function of the run.
double tidy(double x) { return std::round(x * 1e6) / 1e6; }

// Expert ids are free text: quote a field that would break the row.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void writeQueriesCsv(const std::string& path, const SeedRun& run) {
  std::ofstream out = openForWrite(path);
  out << "iteration,episode,rating,sigma_ratio,expert,client,expert_seconds,prediction_visible,"
         "cant_judge\n";
  for (std::size_t i = 0; i < run.result.queries.size(); ++i) {
    const Query& q = run.result.queries[i];
    const RatingProvenance p =
        i < run.result.provenance.size() ? run.result.provenance[i] : RatingProvenance{};
    out << q.iteration << ',' << q.episode_id << ',' << q.rating << ',' << q.sigma_ratio << ','
        << csvField(p.expert_id) << ',' << csvField(p.client_kind) << ',' << p.expert_seconds << ','
        << (p.prediction_visible ? 1 : 0) << ',' << (std::isnan(q.rating) ? 1 : 0) << '\n';
  }
}

void writeSeedCsv(const std::string& path, const SeedRun& run) {
  std::ofstream out = openForWrite(path);
  out << "iteration,rollouts,queries,true_reward,predicted_reward,sample_kl,policy_kl,eta\n";
  for (const IterationRecord& r : run.result.iterations) {
    out << r.iteration << ',' << r.rollouts << ',' << r.queries << ',' << r.true_reward << ','
        << r.predicted_reward << ',' << r.update.sample_kl << ',' << r.update.policy_kl << ','
        << r.update.eta << '\n';
  }
}

bool hasDiagnostics(const SeedRun& run) {
  return std::any_of(run.result.iterations.begin(), run.result.iterations.end(),
                     [](const IterationRecord& r) { return r.diagnostics.has_value(); });
}

void writeDiagnosticsCsv(const std::string& path, const SeedRun& run) {
  std::ofstream out = openForWrite(path);
  out << "iteration,queries,asked,stop,utility,sigma_ratio,signal_std,length_scale,noise_std,"
         "outcome_spread,mu_range,rank_correlation,eta,sample_kl,policy_kl,effective_samples\n";
  for (const IterationRecord& r : run.result.iterations) {
    if (!r.diagnostics) continue;
    const IterationDiagnostics& d = *r.diagnostics;
    const Hyperparameters& h = d.hyperparameters;
    // One length scale per row: the geometric mean of per-dimension ones (their common scale).
    const double length = h.length_scales.size() == 0
                              ? std::numeric_limits<double>::quiet_NaN()
                              : std::exp(h.length_scales.array().log().mean());
    out << r.iteration << ',' << r.queries << ',' << d.loop.asked << ',' << toKey(d.loop.stop)
        << ',' << d.loop.utility << ',' << d.loop.sigma_ratio << ',' << h.signal_std << ','
        << length << ',' << h.noise_std << ',' << d.outcome_spread << ',' << d.mu_range << ','
        << d.rank_correlation << ',' << r.update.eta << ',' << r.update.sample_kl << ','
        << r.update.policy_kl << ',' << r.update.effective_samples << '\n';
  }
}

nlohmann::json summarize(const std::string& task, const std::string& acquisition,
                         const std::vector<SeedRun>& runs, double wall_seconds) {
  std::vector<double> finals, queries;
  nlohmann::json per_seed = nlohmann::json::array();
  for (const SeedRun& r : runs) {
    const int q = r.result.iterations.empty() ? 0 : r.result.iterations.back().queries;
    finals.push_back(r.result.final_true_reward);
    queries.push_back(q);
    const Hyperparameters& h = r.result.final_hyperparameters;
    std::vector<double> lengths;
    for (Eigen::Index i = 0; i < h.length_scales.size(); ++i) {
      lengths.push_back(tidy(h.length_scales[i]));
    }
    per_seed.push_back({{"seed", r.seed},
                        {"final_reward", tidy(r.result.final_true_reward)},
                        {"queries", q},
                        {"hyperparameters",
                         {{"signal_std", tidy(h.signal_std)},
                          {"length_scales", lengths},
                          {"noise_std", tidy(h.noise_std)}}},
                        {"stops",
                         {{"rated_argmax", r.result.stops.rated_argmax},
                          {"threshold", r.result.stops.threshold},
                          {"budget", r.result.stops.budget},
                          {"exhausted", r.result.stops.exhausted}}}});
  }
  nlohmann::json curve = nlohmann::json::array();
  const std::size_t iterations = runs.empty() ? 0 : runs.front().result.iterations.size();
  for (std::size_t i = 0; i < iterations; ++i) {
    std::vector<double> reward, q;
    for (const SeedRun& r : runs) {
      reward.push_back(r.result.iterations.at(i).true_reward);
      q.push_back(r.result.iterations.at(i).queries);
    }
    curve.push_back({{"rollouts", runs.front().result.iterations[i].rollouts},
                     {"reward_mean", tidy(mean(reward))},
                     {"reward_std", tidy(stddev(reward))},
                     {"queries_mean", tidy(mean(q))}});
  }
  const int rollouts = iterations ? runs.front().result.iterations.back().rollouts : 0;
  return {{"task", task},
          {"acquisition", acquisition},
          {"seeds", runs.size()},
          {"rollouts", rollouts},
          {"final_reward", {{"mean", tidy(mean(finals))}, {"std", tidy(stddev(finals))}}},
          {"queries",
           {{"median", median(queries)},
            {"mean", tidy(mean(queries))},
            {"max", queries.empty() ? 0.0 : *std::max_element(queries.begin(), queries.end())}}},
          {"per_seed", per_seed},
          {"curve", curve},
          {"wall_seconds", tidy(wall_seconds)}};
}

Curve curveFromSummary(const nlohmann::json& summary, const std::string& label) {
  Curve c;
  c.label = label;
  for (const auto& p : summary.at("curve")) {
    c.rollouts.push_back(p.at("rollouts").get<double>());
    c.reward_mean.push_back(p.at("reward_mean").get<double>());
    c.reward_std.push_back(p.at("reward_std").get<double>());
    c.queries_mean.push_back(p.at("queries_mean").get<double>());
  }
  return c;
}

void writeJson(const std::string& path, const nlohmann::json& value) {
  std::ofstream out = openForWrite(path);
  out << value.dump(2) << '\n';
}

void writeCurvesSvg(const std::string& path, const std::string& title,
                    const std::vector<Curve>& curves) {
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                   "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  double xmax = 1, rmin = 1e300, rmax = -1e300, qmax = 1;
  for (const Curve& c : curves) {
    for (std::size_t i = 0; i < c.rollouts.size(); ++i) {
      xmax = std::max(xmax, c.rollouts[i]);
      rmin = std::min(rmin, c.reward_mean[i]);
      rmax = std::max(rmax, c.reward_mean[i]);
      qmax = std::max(qmax, c.queries_mean[i]);
    }
  }
  if (!(rmin < rmax)) {
    rmin -= 1;
    rmax += 1;
  }
  const double pad = 0.05 * (rmax - rmin);
  const svg::Panel reward{70, 40,   380,        260,
                          0,  xmax, rmin - pad, std::min(rmax + pad, 1000.0 + pad)};
  const svg::Panel queries{540, 40, 380, 260, 0, xmax, 0, qmax * 1.05};
  std::ostringstream s;
  s << std::setprecision(6) << "<svg xmlns='http://www.w3.org/2000/svg' width='960' height='"
    << 360 + 18 * curves.size()
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n<text x='480' y='22' text-anchor='middle' font-size='15'>"
    << title << "</text>\n";
  svg::axes(s, reward, "Rollouts", "True reward of the policy mean");
  svg::axes(s, queries, "Rollouts", "Expert queries");
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const std::string colour = kColours[k % 8];
    svg::line(s, reward, curves[k].rollouts, curves[k].reward_mean, colour);
    svg::line(s, queries, curves[k].rollouts, curves[k].queries_mean, colour);
    const double y = 362 + 18 * static_cast<double>(k);
    s << "<line x1='70' y1='" << y - 4 << "' x2='95' y2='" << y - 4 << "' stroke='" << colour
      << "' stroke-width='2'/><text x='102' y='" << y << "'>" << curves[k].label << "</text>\n";
  }
  s << "</svg>\n";
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << s.str();
}

void prepareOutputDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the output folder: " + ec.message());
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": exists and is not a folder");
  // The only sure test of writability is to write: permissions, read-only mounts, quotas.
  const std::string probe = dir + "/.arl-write-test";
  {
    std::ofstream out(probe);
    if (!(out << "ok") || !(out.flush())) {
      throw std::runtime_error(dir + ": the output folder is not writable");
    }
  }
  fs::remove(probe, ec);
}

nlohmann::json writeExperimentOutputs(const std::string& dir, const pb::ExperimentConfig& config,
                                      const std::vector<SeedRun>& runs, double wall_seconds,
                                      int jobs) {
  namespace fs = std::filesystem;
  prepareOutputDirectory(dir);
  // Every file is written under a temporary name first and renamed into place only once all of
  // them are complete: a failed write leaves the previous set (or none), never half of each.
  std::vector<std::pair<std::string, std::string>> staged;  // temporary, final
  auto stage = [&](const std::string& name) {
    staged.emplace_back(dir + "/." + name + ".partial", dir + "/" + name);
    return staged.back().first;
  };
  nlohmann::json summary;
  try {
    double simulation = 0.0;
    for (const SeedRun& r : runs) {
      writeSeedCsv(stage("seed-" + std::to_string(r.seed) + ".csv"), r);
      writeQueriesCsv(stage("queries-" + std::to_string(r.seed) + ".csv"), r);
      if (hasDiagnostics(r)) {
        writeDiagnosticsCsv(stage("diagnostics-" + std::to_string(r.seed) + ".csv"), r);
      }
      writeRatingsJsonl(stage("ratings-" + std::to_string(r.seed) + ".jsonl"), r.result.queries,
                        r.result.provenance);
      simulation += r.simulation_seconds;
    }
    const std::string task = taskName(config);
    const std::string acquisition = acquisitionName(config);
    summary = summarize(task, acquisition, runs, wall_seconds);
    std::vector<SeedRollouts> rollouts;
    for (const SeedRun& r : runs) rollouts.push_back({r.seed, &r.result, &r.rollout_ground_truth});
    for (const ReportFile& f : taskKind(config.task()).reportFiles(config, rollouts)) {
      std::ofstream out = openForWrite(stage(f.name));
      if (!(out << f.text) || !out.flush())
        throw std::runtime_error(dir + "/" + f.name + ": write failed");
    }
    writeJson(stage("timing.json"), {{"wall_seconds", wall_seconds},
                                     {"simulation_seconds", simulation},
                                     {"jobs", jobs},
                                     {"wall_over_simulation_per_core",
                                      wall_seconds * jobs / std::max(simulation, 1e-12)}});
    writeCurvesSvg(stage("curves.svg"), task + ", " + std::to_string(runs.size()) + " seeds",
                   {curveFromSummary(summary, acquisition)});
    std::string text;
    google::protobuf::TextFormat::PrintToString(config, &text);
    {
      std::ofstream out = openForWrite(stage("config.txt"));
      if (!(out << text) || !out.flush())
        throw std::runtime_error(dir + "/config.txt: write failed");
    }
    writeJson(stage("summary.json"), summary);  // last: its presence means a complete set
  } catch (...) {
    std::error_code ec;
    for (const auto& [temporary, final_name] : staged) fs::remove(temporary, ec);
    throw;
  }
  for (const auto& [temporary, final_name] : staged) fs::rename(temporary, final_name);
  // Per-seed files of an earlier run with more (or other) seeds would read as part of this one.
  std::set<std::string> current;
  for (const auto& [temporary, final_name] : staged) current.insert(final_name);
  // Of any task, not only this one: the earlier run in this folder may have been another task's.
  auto ofAnyTask = [](const std::string& name) {
    for (const TaskKind* k : taskKinds()) {
      for (const std::string& prefix : k->perSeedPrefixes()) {
        if (name.rfind(prefix + "-", 0) == 0) return true;
      }
    }
    return false;
  };
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    const bool per_seed = ((name.rfind("seed-", 0) == 0 || name.rfind("queries-", 0) == 0 ||
                            name.rfind("diagnostics-", 0) == 0 || ofAnyTask(name)) &&
                           ext == ".csv") ||
                          (name.rfind("ratings-", 0) == 0 && ext == ".jsonl");
    if (per_seed && !current.count(e.path().string())) fs::remove(e.path());
  }
  return summary;
}

}  // namespace arl
