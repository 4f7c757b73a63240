// GP-Hedge (§III-D d, Hoffman et al.): a portfolio that picks member j with probability
// p(j) = exp(eta g_j) / sum_i exp(eta g_i) and lets it nominate; then g_j += mu(o_j+), the
// posterior mean at j's nominee. As the paper states it, only the selected member's gain grows.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "services/reward_model/acquisition_function.h"

namespace arl {

class GpHedge final : public AcquisitionFunction {
 public:
  GpHedge(std::vector<std::unique_ptr<AcquisitionFunction>> portfolio, double eta,
          std::uint64_t seed);
  std::string name() const override { return "Hedge"; }
  // The utility of the member that nominated last (the first member before any nomination).
  Eigen::VectorXd utility(const Prediction& posterior,
                          const AcquisitionContext& context) const override;
  Eigen::Index nominate(const Prediction& posterior, const AcquisitionContext& context,
                        const std::vector<bool>& eligible) override;

  // p(j) for the current gains.
  Eigen::VectorXd probabilities() const;
  const Eigen::VectorXd& gains() const { return gains_; }
  int lastSelected() const { return last_; }

 private:
  std::vector<std::unique_ptr<AcquisitionFunction>> portfolio_;
  double eta_;
  Eigen::VectorXd gains_;
  std::mt19937_64 rng_;
  int last_ = 0;
};

}  // namespace arl
