#include "services/common/grasp_report.h"

#include <fstream>
#include <stdexcept>

#include "sim/grasp_task.h"

namespace arl {

std::vector<LabelMix> iterationLabelMixes(const SeedRun& run, int per_iteration) {
  if (per_iteration < 1) throw std::invalid_argument("iterationLabelMixes: per_iteration < 1");
  std::vector<LabelMix> mixes;
  const auto& gt = run.rollout_ground_truth;
  for (std::size_t i = 0; i + static_cast<std::size_t>(per_iteration) <= gt.size();
       i += static_cast<std::size_t>(per_iteration)) {
    LabelMix m;
    for (std::size_t k = i; k < i + static_cast<std::size_t>(per_iteration); ++k) {
      const int label = graspLabel(gt[k]);
      (label < 0 ? m.failed : label == 0 ? m.rotated : m.upright) += 1;
    }
    mixes.push_back(m);
  }
  return mixes;
}

void writeLabelsCsv(const std::string& path, const SeedRun& run, int per_iteration) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "iteration,rollouts,queries,failed,rotated,upright\n";
  const std::vector<LabelMix> mixes = iterationLabelMixes(run, per_iteration);
  for (std::size_t i = 0; i < mixes.size() && i < run.result.iterations.size(); ++i) {
    const IterationRecord& r = run.result.iterations[i];
    out << r.iteration << ',' << r.rollouts << ',' << r.queries << ',' << mixes[i].failed << ','
        << mixes[i].rotated << ',' << mixes[i].upright << '\n';
  }
}

nlohmann::json graspSummary(const std::vector<SeedRun>& runs, int per_iteration) {
  nlohmann::json per_seed = nlohmann::json::array();
  double share = 0.0;
  int counted = 0;
  for (const SeedRun& r : runs) {
    const std::vector<LabelMix> mixes = iterationLabelMixes(r, per_iteration);
    if (mixes.empty()) continue;
    const LabelMix& m = mixes.back();
    const int q = r.result.iterations.empty() ? 0 : r.result.iterations.back().queries;
    per_seed.push_back({{"seed", r.seed},
                        {"final_failed", m.failed},
                        {"final_rotated", m.rotated},
                        {"final_upright", m.upright},
                        {"queries", q}});
    share += static_cast<double>(m.upright) / per_iteration;
    ++counted;
  }
  return {{"rollouts_per_iteration", per_iteration},
          {"mean_final_upright_share", counted ? share / counted : 0.0},
          {"per_seed", per_seed}};
}

}  // namespace arl
