#include "clients/expert/programmed_expert.h"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

#include "services/policy_search/seed.h"

namespace arl {

ProgrammedExpert::ProgrammedExpert(double noise_std, std::uint64_t experiment_seed)
    : noise_std_(noise_std), seed_(experiment_seed) {
  if (!(noise_std >= 0.0)) {
    throw std::invalid_argument("ProgrammedExpert: noise_std must be >= 0, got " +
                                std::to_string(noise_std));
  }
}

double ProgrammedExpert::rate(std::uint64_t episode_id, double ground_truth) const {
  if (noise_std_ == 0.0) return ground_truth;
  std::mt19937_64 rng(episodeSeed(seed_, SeedStream::kExpert, episode_id));
  std::normal_distribution<double> noise(0.0, noise_std_);
  return ground_truth + noise(rng);
}

double ProgrammedExpert::rateOnScale(std::uint64_t episode_id, double ground_truth,
                                     double scale_min, double scale_max) const {
  return std::min(std::max(rate(episode_id, ground_truth), scale_min), scale_max);
}

}  // namespace arl
