// Micro-benchmark of one rollout of the five-link via-point task (sim/five_link/five_link_task.h): the DMP
// integration and 1000 ODE steps (1 s at 1 kHz) with default FiveLinkOptions, omega ~ N(0, I)
// (100 DMP weights). The benchmark cycles through 16 pre-drawn parameter vectors.
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "sim/five_link/five_link_task.h"

namespace arl::bench {
namespace {

void BM_FiveLinkRollout(benchmark::State& state) {
  const FiveLinkTask task{FiveLinkOptions{}};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::VectorXd> omegas(16, Eigen::VectorXd(task.parameterDim()));
  for (Eigen::VectorXd& w : omegas) {
    for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = normal(rng);
  }
  const Eigen::VectorXd no_context(0);
  std::size_t k = 0;
  double reward = 0.0;
  for (auto _ : state) {
    const Rollout r = task.execute(omegas[k], no_context, k);
    reward = r.ground_truth;
    benchmark::DoNotOptimize(reward);
    k = (k + 1) % omegas.size();
  }
  state.counters["steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * task.options().duration / task.options().time_step,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FiveLinkRollout)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace arl::bench
