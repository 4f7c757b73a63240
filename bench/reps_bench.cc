// Micro-benchmark of one episodic REPS update (services/policy_search/reps.h): N samples of a
// d = 100 parameter policy (the five-link task's DMP weights), omega ~ N(0, I), rewards
// ~ N(500, 100^2) at random, default RepsOptions (epsilon = 1), with a diagonal or a full
// covariance fit. Each iteration updates a copy of the same learner (copied with the timer
// paused), so every iteration solves the same problem.
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "services/policy_search/reps.h"

namespace arl::bench {
namespace {

constexpr int kDim = 100;

std::vector<Sample> makeSamples(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Sample> samples(static_cast<std::size_t>(n));
  for (Sample& s : samples) {
    s.omega.resize(kDim);
    for (int i = 0; i < kDim; ++i) s.omega[i] = normal(rng);
    s.reward = 500.0 + 100.0 * normal(rng);
  }
  return samples;
}

void runUpdate(benchmark::State& state, bool diagonal, bool bounded_step) {
  const int n = static_cast<int>(state.range(0));
  RepsOptions options;
  options.diagonal_covariance = diagonal;
  options.bounded_step = bounded_step;
  const Reps base(
      GaussianPolicy(Eigen::VectorXd::Zero(kDim), Eigen::MatrixXd::Identity(kDim, kDim)), options);
  const std::vector<Sample> samples = makeSamples(n, 7);
  UpdateReport report;
  for (auto _ : state) {
    state.PauseTiming();  // ~1 us, against >= 0.5 ms for the update
    Reps reps = base;
    state.ResumeTiming();
    report = reps.update(samples);
    benchmark::DoNotOptimize(report);
    state.PauseTiming();
    reps = base;  // the updated learner is destroyed outside the timed region
    state.ResumeTiming();
  }
  state.counters["evals"] = report.evaluations;
  state.counters["sample_kl"] = report.sample_kl;
  state.counters["policy_kl"] = report.policy_kl;
  state.counters["ess"] = report.effective_samples;
}

void BM_RepsUpdateDiag(benchmark::State& state) { runUpdate(state, true, false); }
void BM_RepsUpdateFull(benchmark::State& state) { runUpdate(state, false, false); }
void BM_RepsUpdateFullBounded(benchmark::State& state) { runUpdate(state, false, true); }
void BM_RepsUpdateDiagBounded(benchmark::State& state) { runUpdate(state, true, true); }

void sampleCounts(benchmark::internal::Benchmark* b) {
  b->ArgName("N")->Unit(benchmark::kMicrosecond);
  for (int n : {30, 50, 100, 200, 400, 800}) b->Arg(n);
}
BENCHMARK(BM_RepsUpdateDiag)->Apply(sampleCounts);
BENCHMARK(BM_RepsUpdateFull)->Apply(sampleCounts);
// With bounded_step the full-covariance fit is bisected toward the old policy (40 KL evaluations).
BENCHMARK(BM_RepsUpdateFullBounded)->Apply(sampleCounts);
// Diagonal policies (the default) take klDivergence's O(d) path.
BENCHMARK(BM_RepsUpdateDiagBounded)->Apply(sampleCounts);

// klDivergence between two full 100-dim Gaussians for N identical (empty) contexts: Reps::update
// now passes one (0 x 1) for a non-contextual policy; N > 1 shows what that saves.
void BM_KlDivergenceNonContextual(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd b(kDim, kDim);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = normal(rng);
  Eigen::VectorXd mean(kDim);
  for (Eigen::Index i = 0; i < kDim; ++i) mean[i] = normal(rng);
  const GaussianPolicy p(mean, b * b.transpose() / kDim + Eigen::MatrixXd::Identity(kDim, kDim));
  const GaussianPolicy q(Eigen::VectorXd::Zero(kDim), Eigen::MatrixXd::Identity(kDim, kDim));
  const Eigen::MatrixXd contexts(0, n);
  double kl = 0.0;
  for (auto _ : state) {
    kl = klDivergence(p, q, contexts);
    benchmark::DoNotOptimize(kl);
  }
  state.counters["kl"] = kl;
}
BENCHMARK(BM_KlDivergenceNonContextual)
    ->ArgName("N")
    ->Arg(1)
    ->Arg(30)
    ->Arg(100)
    ->Arg(800)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace arl::bench
