// The ARL side of the scikit-learn comparison (sklearn_gp_compare.py, run_gp_compare.sh): reads
// the training and candidate CSVs the Python script writes, fits the GP reward model from
// theta = (1, 1, 1) with 5 L-BFGS starts (the current theta + `--restarts` random ones, within
// the bounds of synthetic_gp_data.h unless overridden), predicts the candidates, and prints
// one JSON object: median seconds of fit + predict over `--repeats` runs, the log marginal
// likelihood reached and the fitted hyperparameters.
//
//   gp_compare --train=train_100.csv --test=test.csv [--restarts=4] [--seed=1] [--repeats=3]
//              [--predictions=out.csv] [--eval-theta=signal_std,length_scale,noise_std]
//              [--min-signal-std=..] [--max-signal-std=..] [--min-length-scale=..]
//              [--max-length-scale=..] [--min-noise-std=..] [--max-noise-std=..]
//
// CSV format: a header line, then one row per outcome: o_1..o_5[,rating]; the training file's
// last column is the rating. With --eval-theta it only prints the LML of that theta on the
// training data (to cross-check the two implementations' likelihoods).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/synthetic_gp_data.h"
#include "services/reward_model/reward_model.h"

namespace {

using arl::bench::kOutcomeDim;

// Rows of numbers after a header line.
std::vector<std::vector<double>> readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      std::size_t used = 0;
      row.push_back(std::stod(cell, &used));
      if (used == 0)
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": bad number");
    }
    if (!rows.empty() && row.size() != rows.front().size()) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": wrong column count");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

Eigen::MatrixXd outcomesOf(const std::vector<std::vector<double>>& rows, const std::string& path) {
  Eigen::MatrixXd o(kOutcomeDim, static_cast<Eigen::Index>(rows.size()));
  for (std::size_t j = 0; j < rows.size(); ++j) {
    if (rows[j].size() < static_cast<std::size_t>(kOutcomeDim)) {
      throw std::runtime_error(path + ": rows need " + std::to_string(kOutcomeDim) + " outcomes");
    }
    for (int i = 0; i < kOutcomeDim; ++i) {
      o(i, static_cast<Eigen::Index>(j)) = rows[j][static_cast<std::size_t>(i)];
    }
  }
  return o;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string jsonList(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v[i]);
    s += (i ? ", " : "") + std::string(buf);
  }
  return s + "]";
}

int run(int argc, char** argv) {
  std::string train_path, test_path, predictions_path, eval_theta;
  int restarts = 4, repeats = 3;
  std::uint64_t seed = 1;
  arl::HyperparameterBounds bounds = arl::bench::fitBounds();
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const auto eq = arg.find('=');
    const std::string key = arg.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    if (key == "--train")
      train_path = value;
    else if (key == "--test")
      test_path = value;
    else if (key == "--predictions")
      predictions_path = value;
    else if (key == "--eval-theta")
      eval_theta = value;
    else if (key == "--restarts")
      restarts = std::stoi(value);
    else if (key == "--repeats")
      repeats = std::max(1, std::stoi(value));
    else if (key == "--seed")
      seed = std::stoull(value);
    else if (key == "--min-signal-std")
      bounds.min_signal_std = std::stod(value);
    else if (key == "--max-signal-std")
      bounds.max_signal_std = std::stod(value);
    else if (key == "--min-length-scale")
      bounds.min_length_scale = std::stod(value);
    else if (key == "--max-length-scale")
      bounds.max_length_scale = std::stod(value);
    else if (key == "--min-noise-std")
      bounds.min_noise_std = std::stod(value);
    else if (key == "--max-noise-std")
      bounds.max_noise_std = std::stod(value);
    else
      throw std::invalid_argument("unknown argument " + arg);
  }
  if (train_path.empty()) throw std::invalid_argument("--train=FILE is required");

  const auto train = readCsv(train_path);
  const Eigen::MatrixXd outcomes = outcomesOf(train, train_path);
  Eigen::VectorXd ratings(outcomes.cols());
  for (std::size_t j = 0; j < train.size(); ++j) {
    if (train[j].size() != static_cast<std::size_t>(kOutcomeDim) + 1) {
      throw std::runtime_error(train_path + ": rows need 5 outcomes and a rating");
    }
    ratings[static_cast<Eigen::Index>(j)] = train[j].back();
  }
  const int n = static_cast<int>(outcomes.cols());
  arl::RewardModel base(kOutcomeDim, arl::bench::fitStart());
  for (int j = 0; j < n; ++j) base.addRating(outcomes.col(j), ratings[j]);

  if (!eval_theta.empty()) {
    arl::Hyperparameters theta;
    double s = 0, l = 0, z = 0;
    if (std::sscanf(eval_theta.c_str(), "%lf,%lf,%lf", &s, &l, &z) != 3) {
      throw std::invalid_argument("--eval-theta=signal_std,length_scale,noise_std");
    }
    theta.signal_std = s;
    theta.length_scales = Eigen::VectorXd::Constant(1, l);
    theta.noise_std = z;
    std::printf("{\"n\": %d, \"lml\": %.10g}\n", n, base.logMarginalLikelihood(theta, nullptr));
    return 0;
  }
  if (test_path.empty()) throw std::invalid_argument("--test=FILE is required");
  const auto test = readCsv(test_path);
  const Eigen::MatrixXd candidates = outcomesOf(test, test_path);

  std::vector<double> total, fit_s, predict_s;
  arl::RewardModel::FitResult fit;
  arl::RewardModel fitted = base;
  arl::Prediction prediction;
  for (int r = 0; r < repeats; ++r) {
    arl::RewardModel model = base;
    const auto t0 = std::chrono::steady_clock::now();
    fit = model.fitHyperparameters(bounds, restarts, seed);
    const auto t1 = std::chrono::steady_clock::now();
    prediction = model.predict(candidates);
    const auto t2 = std::chrono::steady_clock::now();
    fit_s.push_back(std::chrono::duration<double>(t1 - t0).count());
    predict_s.push_back(std::chrono::duration<double>(t2 - t1).count());
    total.push_back(std::chrono::duration<double>(t2 - t0).count());
    fitted = std::move(model);
  }
  if (!predictions_path.empty()) {
    std::ofstream out(predictions_path);
    out << "mean,latent_variance\n";
    out.precision(17);
    for (Eigen::Index j = 0; j < prediction.mean.size(); ++j) {
      out << prediction.mean[j] << ',' << prediction.variance[j] << '\n';
    }
  }
  const arl::Hyperparameters& theta = fitted.hyperparameters();
  std::printf(
      "{\"impl\": \"arl\", \"n\": %d, \"candidates\": %d, \"starts\": %d, \"seconds\": %.6g, "
      "\"seconds_all\": %s, \"fit_seconds\": %.6g, \"predict_seconds\": %.6g, \"lml\": %.10g, "
      "\"evaluations\": %d, \"signal_std\": %.10g, \"length_scale\": %.10g, "
      "\"noise_std\": %.10g}\n",
      n, static_cast<int>(candidates.cols()), restarts + 1, median(total), jsonList(total).c_str(),
      median(fit_s), median(predict_s), fit.log_marginal_likelihood, fit.evaluations,
      theta.signal_std, theta.length_scales[0], theta.noise_std);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "gp_compare: " << e.what() << '\n';
    return 1;
  }
}
