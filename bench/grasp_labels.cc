// Measures the grasping task's label mix under random parameters (omega ~ N(0, I), the initial
// policy's distribution) and whether the outcome (fingertip force magnitudes) separates the
// classes: leave-one-out k-nearest-neighbour accuracy against the majority class's share.
//   grasp_labels [samples=200] [box|pestle] [gain_scale] [shake_amplitude] [shake_frequency]
//                [local_std] [failure=FINGER:JOINT:stuck|limp|weak]
// With local_std > 0, omega is drawn around a good grasp (25, 30, 30 degrees per finger) with
// that std instead: the region a learner ends in, where "rotated" and "upright" meet.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_args.h"
#include "sim/grasp/grasp_task.h"

int main(int argc, char** argv) {
  const char* me = "grasp_labels";
  const int n =
      argc > 1 ? static_cast<int>(arl::bench::wholeNumber(me, "samples", argv[1], 1)) : 200;
  arl::GraspOptions o;
  if (argc > 2 && std::strcmp(argv[2], "pestle") == 0) {
    o.object = arl::GraspObject::kPestle;
  } else if (argc > 2 && std::strcmp(argv[2], "box") != 0) {
    std::fprintf(stderr, "%s: the object must be box or pestle, got '%s'\n", me, argv[2]);
    return 2;
  }
  if (argc > 3) o.gain_scale = arl::bench::realNumber(me, "gain_scale", argv[3]);
  if (argc > 4) o.shake_amplitude = arl::bench::realNumber(me, "shake_amplitude", argv[4]);
  if (argc > 5) o.shake_frequency = arl::bench::realNumber(me, "shake_frequency", argv[5]);
  const double local_std = argc > 6 ? arl::bench::realNumber(me, "local_std", argv[6]) : 0.0;
  if (argc > 7) {  // a failed joint (Fig. 10, third trial): which grasps the broken hand admits
    int finger = 0, joint = 0;
    char mode[16] = {};
    if (std::sscanf(argv[7], "%d:%d:%15s", &finger, &joint, mode) != 3) {
      std::fprintf(stderr, "failure: FINGER:JOINT:stuck|limp|weak, got %s\n", argv[7]);
      return 2;
    }
    const std::string m = mode;
    if (m != "stuck" && m != "limp" && m != "weak") {
      std::fprintf(stderr, "failure mode: stuck, limp or weak, got %s\n", mode);
      return 2;
    }
    o.failure = arl::JointFailure{finger, joint,
                                  m == "stuck"  ? arl::JointFailureMode::kStuck
                                  : m == "weak" ? arl::JointFailureMode::kWeak
                                                : arl::JointFailureMode::kLimp};
  }
  const arl::GraspTask task(o);
  Eigen::VectorXd centre = Eigen::VectorXd::Zero(9);
  if (local_std > 0.0) {
    Eigen::VectorXd q(9);
    for (int f = 0; f < 3; ++f)
      q.segment<3>(3 * f) << 25 * M_PI / 180, 30 * M_PI / 180, 30 * M_PI / 180;
    centre = task.omegaFor(q);
  }
  const double spread = local_std > 0.0 ? local_std : 1.0;
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::VectorXd> outcomes;
  std::vector<int> labels;
  int count[3] = {0, 0, 0};
  double force[3][3] = {};
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd w(9);
    for (int k = 0; k < 9; ++k) w[k] = centre[k] + spread * normal(rng);
    const arl::Rollout r = task.execute(w, Eigen::VectorXd(0), 0);
    const int label = arl::graspLabel(r.ground_truth);
    outcomes.push_back(r.outcome);
    labels.push_back(label);
    ++count[label + 1];
    for (int f = 0; f < 3; ++f) force[label + 1][f] += r.outcome[f];
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s gain_scale %.2f shake %.3f m %.1f Hz, %d samples, %.3f s per rollout\n",
              task.name().c_str(), o.gain_scale, o.shake_amplitude, o.shake_frequency, n,
              seconds / n);
  const char* names[3] = {"failed", "rotated", "upright"};
  for (int c = 0; c < 3; ++c) {
    std::printf("  %-8s %5.1f %%  mean forces", names[c], 100.0 * count[c] / n);
    for (int f = 0; f < 3; ++f) std::printf(" %6.2f", count[c] ? force[c][f] / count[c] : 0.0);
    std::printf(" N\n");
  }
  // Leave-one-out 5-NN on the force vectors.
  int correct = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<double, int>> d;
    for (int j = 0; j < n; ++j) {
      if (j != i) d.emplace_back((outcomes[i] - outcomes[j]).squaredNorm(), labels[j]);
    }
    std::partial_sort(d.begin(), d.begin() + 5, d.end());
    int votes[3] = {0, 0, 0};
    for (int k = 0; k < 5; ++k) ++votes[d[k].second + 1];
    const int best = static_cast<int>(std::max_element(votes, votes + 3) - votes) - 1;
    correct += best == labels[i];
  }
  std::printf("  5-NN accuracy %.3f, majority class %.3f\n", static_cast<double>(correct) / n,
              static_cast<double>(*std::max_element(count, count + 3)) / n);
  // The same among the lifted grasps only: rotated against upright.
  int lifted = 0, right = 0;
  for (int i = 0; i < n; ++i) {
    if (labels[i] < 0) continue;
    std::vector<std::pair<double, int>> d;
    for (int j = 0; j < n; ++j) {
      if (j != i && labels[j] >= 0)
        d.emplace_back((outcomes[i] - outcomes[j]).squaredNorm(), labels[j]);
    }
    if (d.size() < 5) continue;
    std::partial_sort(d.begin(), d.begin() + 5, d.end());
    int up = 0;
    for (int k = 0; k < 5; ++k) up += d[k].second;
    ++lifted;
    right += (up >= 3 ? 1 : 0) == labels[i];
  }
  if (lifted > 0) {
    const int major = std::max(count[1], count[2]);
    std::printf("  lifted only: 5-NN rotated/upright accuracy %.3f, majority %.3f (%d grasps)\n",
                static_cast<double>(right) / lifted,
                static_cast<double>(major) / (count[1] + count[2]), lifted);
  }
  return 0;
}
