// Micro-benchmarks of the GP reward model (services/reward_model/reward_model.h) on synthetic
// five-dimensional outcomes (synthetic_gp_data.h), at n = 50 ... 800 ratings:
//   BM_GpAddRating      one addRating to a model of n ratings, fixed theta (O(n^2) row append)
//   BM_GpRefactorise    setHyperparameters with unchanged theta: the O(n^3) refactorisation that
//                       addRating avoids (reference point)
//   BM_GpPredict800     predict() at 800 candidate outcomes (mean and latent variance)
//   BM_GpLmlGradient    one log marginal likelihood + gradient, the fit's unit of work
//   BM_GpLmlGradientShortLength  the same at length scale 0.02 (subnormal kernel entries)
//   BM_GpFit            fitHyperparameters(bounds, restarts = 4, seed = 1): 5 L-BFGS starts
//                       (the current theta + 4 random), from theta = (1, 1, 1)
//   BM_GpFitPredict800  the fit followed by predict() at 800 candidates (compare with
//                       scikit-learn, sklearn_gp_compare.py)
// Counters: lml (log marginal likelihood reached), evals (LML evaluations), theta0, theta1,
// noise (the fitted hyperparameters).
#include <chrono>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/synthetic_gp_data.h"
#include "services/reward_model/reward_model.h"

namespace arl::bench {
namespace {

constexpr std::uint64_t kTrainSeed = 42;
constexpr std::uint64_t kExtraSeed = 43;
constexpr std::uint64_t kCandidateSeed = 44;
constexpr int kCandidates = 800;
constexpr int kExtraOutcomes = 64;

// Fixed hyperparameters for the add / predict benchmarks: about what the fit finds on this data.
Hyperparameters fixedTheta() {
  Hyperparameters theta;
  theta.signal_std = 450.0;
  theta.length_scales = Eigen::VectorXd::Constant(1, 3.0);
  theta.noise_std = 24.0;
  return theta;
}

RewardModel makeModel(int n, const Hyperparameters& theta) {
  const SyntheticData data = makeSyntheticData(n, kTrainSeed);
  RewardModel model(kOutcomeDim, theta);
  for (int j = 0; j < n; ++j) model.addRating(data.outcomes.col(j), data.ratings[j]);
  return model;
}

void setFitCounters(benchmark::State& state, const RewardModel& model,
                    const RewardModel::FitResult& fit) {
  state.counters["lml"] = fit.log_marginal_likelihood;
  state.counters["evals"] = fit.evaluations;
  state.counters["theta0"] = model.hyperparameters().signal_std;
  state.counters["theta1"] = model.hyperparameters().length_scales[0];
  state.counters["noise"] = model.hyperparameters().noise_std;
}

// n = 50, 100, 200, 400, 800 ratings.
void allSizes(benchmark::internal::Benchmark* b) {
  b->ArgName("n");
  for (int n : {50, 100, 200, 400, 800}) b->Arg(n);
}

void BM_GpAddRating(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const RewardModel base = makeModel(n, fixedTheta());
  const SyntheticData extra = makeSyntheticData(kExtraOutcomes, kExtraSeed);
  int k = 0;
  for (auto _ : state) {
    RewardModel model = base;  // copied outside the timed region (manual timing)
    const Eigen::VectorXd o = extra.outcomes.col(k);
    const auto start = std::chrono::steady_clock::now();
    model.addRating(o, extra.ratings[k]);
    const auto stop = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(model.ratings().data());
    state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
    k = (k + 1) % kExtraOutcomes;
  }
  state.counters["n"] = n;
}
BENCHMARK(BM_GpAddRating)->Apply(allSizes)->UseManualTime()->Unit(benchmark::kMicrosecond);

// What addRating's O(n^2) is made of, on a Cholesky factor of the model's size n:
//   part 0: chol_.conservativeResize(n + 1, n + 1), a reallocation and copy of the whole factor
//   part 1: the triangular solve L l = k for the new row
//   part 2: solveAlpha, two triangular solves with L and L^T
void BM_GpAddRatingParts(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int part = static_cast<int>(state.range(1));
  const RewardModel model = makeModel(n, fixedTheta());
  const Eigen::MatrixXd k = model.outcomes().transpose() * model.outcomes();  // any n x n
  Eigen::MatrixXd chol = Eigen::MatrixXd::Identity(n, n);
  chol.triangularView<Eigen::StrictlyLower>() = 1e-3 * k;
  const Eigen::VectorXd rhs = model.ratings();
  for (auto _ : state) {
    Eigen::MatrixXd m = chol;  // copied outside the timed region
    Eigen::VectorXd v = rhs;
    const auto start = std::chrono::steady_clock::now();
    if (part == 0) {
      m.conservativeResize(n + 1, n + 1);
    } else if (part == 1) {
      m.triangularView<Eigen::Lower>().solveInPlace(v);
    } else {
      m.triangularView<Eigen::Lower>().solveInPlace(v);
      m.triangularView<Eigen::Lower>().transpose().solveInPlace(v);
    }
    const auto stop = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(m.data());
    benchmark::DoNotOptimize(v.data());
    state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
  }
}
BENCHMARK(BM_GpAddRatingParts)
    ->ArgNames({"n", "part"})
    ->ArgsProduct({{200, 800}, {0, 1, 2}})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

void BM_GpRefactorise(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  RewardModel model = makeModel(n, fixedTheta());
  const Hyperparameters theta = fixedTheta();
  for (auto _ : state) {
    model.setHyperparameters(theta);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GpRefactorise)->Apply(allSizes)->Unit(benchmark::kMicrosecond);

void BM_GpPredict800(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const RewardModel model = makeModel(n, fixedTheta());
  const Eigen::MatrixXd candidates = makeSyntheticData(kCandidates, kCandidateSeed).outcomes;
  for (auto _ : state) {
    Prediction p = model.predict(candidates);
    benchmark::DoNotOptimize(p.mean.data());
    benchmark::DoNotOptimize(p.variance.data());
  }
}
BENCHMARK(BM_GpPredict800)->Apply(allSizes)->Unit(benchmark::kMicrosecond);

void lmlGradientLoop(benchmark::State& state, const RewardModel& model,
                     const Hyperparameters& theta) {
  Eigen::VectorXd gradient;
  double lml = 0.0;
  for (auto _ : state) {
    lml = model.logMarginalLikelihood(theta, &gradient);
    benchmark::DoNotOptimize(lml);
    benchmark::DoNotOptimize(gradient.data());
  }
  state.counters["lml"] = lml;
}

void BM_GpLmlGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  lmlGradientLoop(state, makeModel(n, fixedTheta()), fixedTheta());
}
BENCHMARK(BM_GpLmlGradient)->Apply(allSizes)->Unit(benchmark::kMillisecond);

// The same at a short length scale (0.02, inside the fit's box [0.01, 100], where random restarts
// land): most of K underflows, and the entries that end up subnormal make every kernel,
// Cholesky and product operation far slower than at the fitted theta.
void BM_GpLmlGradientShortLength(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Hyperparameters theta = fixedTheta();
  theta.length_scales[0] = 0.02;
  lmlGradientLoop(state, makeModel(n, fixedTheta()), theta);
}
BENCHMARK(BM_GpLmlGradientShortLength)
    ->ArgName("n")
    ->Arg(200)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond);

constexpr int kRestarts = 4;  // + the start from the current theta = 5 L-BFGS runs
constexpr std::uint64_t kFitSeed = 1;

// Hyperparameter fit (5 L-BFGS starts) from a fresh copy of the n-rating model each iteration,
// optionally followed by predicting 800 candidates (the scikit-learn comparison's unit of work).
void fitLoop(benchmark::State& state, bool predict) {
  const int n = static_cast<int>(state.range(0));
  const RewardModel base = makeModel(n, fitStart());
  const Eigen::MatrixXd candidates = makeSyntheticData(kCandidates, kCandidateSeed).outcomes;
  RewardModel::FitResult fit;
  RewardModel fitted = base;
  for (auto _ : state) {
    state.PauseTiming();
    RewardModel model = base;
    state.ResumeTiming();
    fit = model.fitHyperparameters(fitBounds(), kRestarts, kFitSeed);
    benchmark::DoNotOptimize(fit);
    if (predict) {
      Prediction p = model.predict(candidates);
      benchmark::DoNotOptimize(p.mean.data());
      benchmark::DoNotOptimize(p.variance.data());
    }
    state.PauseTiming();
    fitted = std::move(model);
    state.ResumeTiming();
  }
  setFitCounters(state, fitted, fit);
}

void BM_GpFit(benchmark::State& state) { fitLoop(state, false); }
void BM_GpFitPredict800(benchmark::State& state) { fitLoop(state, true); }

// A fit at n = 800 takes seconds: one iteration per repetition there.
void fitArgs(benchmark::internal::Benchmark* b) { b->ArgName("n")->Unit(benchmark::kMillisecond); }
BENCHMARK(BM_GpFit)->Apply(fitArgs)->Arg(50)->Arg(100)->Arg(200)->Arg(400);
BENCHMARK(BM_GpFit)->Apply(fitArgs)->Arg(800)->Iterations(1);
BENCHMARK(BM_GpFitPredict800)->Apply(fitArgs)->Arg(50)->Arg(100)->Arg(200)->Arg(400);
BENCHMARK(BM_GpFitPredict800)->Apply(fitArgs)->Arg(800)->Iterations(1);

}  // namespace
}  // namespace arl::bench
