// Per-iteration diagnostics of active reward learning (issue 17): what a user reads to see why a
// learner stalls. The diagnosis in docs/RESULTS.md: as the policy contracts, an iteration's
// outcomes shrink far below the GP's length scale theta1, mu over the iteration flattens, the
// query loop ends on a rated argmax every time and REPS's eta collapses. Each of those is a column
// here, beside the model's ability to rank the iteration's samples (REPS is invariant to affine
// changes of the rewards, so their ranking is what its update uses).
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "services/reward_model/acquisition_algorithm.h"
#include "services/reward_model/hyperparameters.h"

namespace arl {

struct IterationDiagnostics {
  LoopReport loop;                  // the query loop: queries, why it stopped, u and sigma ratio
  Hyperparameters hyperparameters;  // after the loop (in the model's units)
  // RMS distance of the iteration's outcomes from their centroid, in the model's units (outcomes
  // divided by the outcome scale), so that it compares with the length scales.
  double outcome_spread = 0.0;
  double mu_range = 0.0;  // max - min of mu over the iteration's samples
  // Spearman's rank correlation of mu with the ground truth over the iteration's samples (NaN
  // without a ground truth, or when either is constant).
  double rank_correlation = std::numeric_limits<double>::quiet_NaN();
};

// Spearman's rho of two equally long vectors (ties share their mean rank); NaN if either is
// constant or they have fewer than two entries.
double spearman(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

// RMS distance of the columns of `outcomes` from their mean column (0 for fewer than two).
double outcomeSpread(const Eigen::MatrixXd& outcomes);

// The diagnostics of one iteration: its outcomes (d x N, in the task's units), mu at them, their
// ground truth (empty: none), and the acquisition algorithm after its query loop.
IterationDiagnostics diagnose(const AcquisitionAlgorithm& acquisition,
                              const Eigen::MatrixXd& outcomes, const Eigen::VectorXd& mu,
                              const Eigen::VectorXd& ground_truth);
// The same from what the reward service reports (the DDS path): the loop, the hyperparameters
// after it and the outcome scale.
IterationDiagnostics diagnose(const LoopReport& loop, const Hyperparameters& hyperparameters,
                              double outcome_scale, const Eigen::MatrixXd& outcomes,
                              const Eigen::VectorXd& mu, const Eigen::VectorXd& ground_truth);

}  // namespace arl
