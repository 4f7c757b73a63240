// GP-Hedge (§III-D d, Hoffman et al.): a portfolio that picks member j with probability
// p(j) = exp(eta g_j) / sum_i exp(eta g_i) and lets it nominate; once the selected nominee is
// rated, gains grow by mu(o_j+), the updated posterior mean at member j's nominee. Hoffman et al.
// update every member's gain with the mean at its own nominee (the default here); the paper's text
// reads as updating only the selected member, which with rewards on a +-1000 scale locks the
// portfolio onto its first pick.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "services/reward_model/acquisition_function.h"

namespace arl {

enum class HedgeUpdate {
  kAllMembers,  // Hoffman et al. (2011)
  kSelected,    // the paper's wording
};

class GpHedge final : public AcquisitionFunction {
 public:
  GpHedge(std::vector<std::unique_ptr<AcquisitionFunction>> portfolio, double eta,
          std::uint64_t seed, HedgeUpdate update = HedgeUpdate::kAllMembers);
  std::string name() const override { return "Hedge"; }
  // The utility of the member that nominated last (the first member before any nomination).
  Eigen::VectorXd utility(const Prediction& posterior,
                          const AcquisitionContext& context) const override;
  Eigen::Index nominate(const Prediction& posterior, const AcquisitionContext& context,
                        const std::vector<bool>& eligible) override;
  void observe(const Prediction& updated) override;

  // p(j) for the current gains.
  Eigen::VectorXd probabilities() const;
  const Eigen::VectorXd& gains() const { return gains_; }
  int lastSelected() const { return last_; }

 private:
  std::vector<std::unique_ptr<AcquisitionFunction>> portfolio_;
  double eta_;
  HedgeUpdate update_;
  Eigen::VectorXd gains_;
  std::mt19937_64 rng_;
  int last_ = 0;
  std::vector<Eigen::Index> nominees_;  // of the last nomination, until it is observed
};

}  // namespace arl
