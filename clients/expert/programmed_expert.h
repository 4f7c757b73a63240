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
  double noiseStd() const { return noise_std_; }

 private:
  double noise_std_;
  std::uint64_t seed_;
};

}  // namespace arl
