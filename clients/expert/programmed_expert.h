// The programmed noisy expert of the paper's simulated evaluations (§IV-A): it returns the
// task's ground-truth reward plus white Gaussian noise (std 20 by default), seeded per episode
// so that a rating does not depend on when or by which process it was asked.
#pragma once

#include <cstdint>

namespace arl {

class ProgrammedExpert {
 public:
  ProgrammedExpert(double noise_std, std::uint64_t experiment_seed);
  double rate(std::uint64_t episode_id, double ground_truth) const;
  // The same rating, as a person would give it on a bar from `scale_min` to `scale_max`: a noisy
  // rating beyond an end is given at that end (the reward service refuses one outside).
  double rateOnScale(std::uint64_t episode_id, double ground_truth, double scale_min,
                     double scale_max) const;
  double noiseStd() const { return noise_std_; }

 private:
  double noise_std_;
  std::uint64_t seed_;
};

}  // namespace arl
