#include "services/reward_model/gp_hedge.h"

#include <stdexcept>
#include <string>

namespace arl {

GpHedge::GpHedge(std::vector<std::unique_ptr<AcquisitionFunction>> portfolio, double eta,
                 std::uint64_t seed, HedgeUpdate update)
    : portfolio_(std::move(portfolio)),
      eta_(eta),
      update_(update),
      gains_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(portfolio_.size()))),
      rng_(seed) {
  if (portfolio_.empty()) throw std::invalid_argument("GP-Hedge: the portfolio is empty");
  if (!(eta > 0.0)) {
    throw std::invalid_argument("GP-Hedge: eta must be > 0, got " + std::to_string(eta));
  }
}

Eigen::VectorXd GpHedge::probabilities() const {
  // Softmax shifted by the largest gain so that large rewards (the scale is +-1000) don't overflow.
  const Eigen::ArrayXd z = eta_ * (gains_.array() - gains_.maxCoeff());
  const Eigen::ArrayXd e = z.exp();
  return (e / e.sum()).matrix();
}

Eigen::VectorXd GpHedge::utility(const Prediction& posterior,
                                 const AcquisitionContext& context) const {
  return portfolio_[static_cast<std::size_t>(last_)]->utility(posterior, context);
}

Eigen::Index GpHedge::nominate(const Prediction& posterior, const AcquisitionContext& context,
                               const std::vector<bool>& eligible) {
  const Eigen::VectorXd p = probabilities();
  std::discrete_distribution<int> pick(p.data(), p.data() + p.size());
  last_ = pick(rng_);
  nominees_.assign(portfolio_.size(), -1);
  for (std::size_t j = 0; j < portfolio_.size(); ++j) {
    const auto member = static_cast<int>(j);
    if (update_ == HedgeUpdate::kSelected && member != last_) continue;
    nominees_[j] = portfolio_[j]->nominate(posterior, context, eligible);
  }
  return nominees_[static_cast<std::size_t>(last_)];
}

void GpHedge::observe(const Prediction& updated) {
  // g_j += mu_t(x_j): the mean at each member's nominee under the posterior that includes the
  // rating just made (Hoffman et al. 2011, Algorithm 2).
  for (std::size_t j = 0; j < nominees_.size(); ++j) {
    const Eigen::Index n = nominees_[j];
    if (n >= 0 && n < updated.mean.size()) gains_[static_cast<Eigen::Index>(j)] += updated.mean[n];
  }
  nominees_.clear();
}

}  // namespace arl
