#include "sim/grasp/grasp_report.h"

#include <sstream>
#include <stdexcept>

#include "sim/grasp/grasp_task.h"

namespace arl {

std::vector<LabelMix> iterationLabelMixes(const SeedRollouts& run, int per_iteration) {
  if (per_iteration < 1) throw std::invalid_argument("iterationLabelMixes: per_iteration < 1");
  std::vector<LabelMix> mixes;
  const auto& gt = *run.rollout_ground_truth;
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

std::string labelsCsv(const SeedRollouts& run, int per_iteration) {
  std::ostringstream out;
  out << "iteration,rollouts,queries,failed,rotated,upright\n";
  const std::vector<LabelMix> mixes = iterationLabelMixes(run, per_iteration);
  const auto& iterations = run.result->iterations;
  for (std::size_t i = 0; i < mixes.size() && i < iterations.size(); ++i) {
    const IterationRecord& r = iterations[i];
    out << r.iteration << ',' << r.rollouts << ',' << r.queries << ',' << mixes[i].failed << ','
        << mixes[i].rotated << ',' << mixes[i].upright << '\n';
  }
  return out.str();
}

nlohmann::json graspSummary(const std::vector<SeedRollouts>& runs, int per_iteration) {
  nlohmann::json per_seed = nlohmann::json::array();
  double share = 0.0;
  int counted = 0;
  for (const SeedRollouts& r : runs) {
    const std::vector<LabelMix> mixes = iterationLabelMixes(r, per_iteration);
    if (mixes.empty()) continue;
    const LabelMix& m = mixes.back();
    const auto& iterations = r.result->iterations;
    const int q = iterations.empty() ? 0 : iterations.back().queries;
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
