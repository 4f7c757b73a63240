#!/usr/bin/env python3
"""Fit + predict 800 with scikit-learn's GaussianProcessRegressor and with ARL's RewardModel on
exactly the same synthetic data, and compare seconds and the log marginal likelihood reached.

Data (the formula of bench/synthetic_gp_data.h, drawn here with numpy and written to CSV so the
C++ side, bench/gp_compare.cc, reads the same numbers):
    o ~ U[-1, 1]^5,  R(o) = 1000 - 100 |A o - p| + N(0, 20^2),
    A = [[1, .8, .6, .4, .2], [.2, .4, .6, .8, 1]],  p = (0.5, -0.3).
Training sets are the first n rows of one draw of 1000 (seed --data-seed); the 800 candidates are a separate
draw (seed --data-seed + 1).

The model is the same on both sides: zero prior mean (normalize_y=False), squared-exponential
kernel with a signal variance and an isotropic length scale, white noise:
    sklearn  ConstantKernel(theta0^2) * RBF(theta1) + WhiteKernel(beta)      (alpha = 1e-10 default)
    ARL      RewardModel(5, {theta0, theta1, sqrt(beta)}, PriorMean::kZero)
Both start from theta0 = theta1 = beta = 1 (scikit-learn's defaults) and run L-BFGS(-B) from that
start plus 4 random starts (sklearn n_restarts_optimizer=4, ARL restarts=4) drawn uniformly in
log space within the same box. ARL's bounds are on standard deviations, sklearn's ConstantKernel
and WhiteKernel bounds on variances, so sklearn gets the squares:
    signal std [1e-1, 1e4]  -> constant_value_bounds [1e-2, 1e8]
    length     [1e-2, 1e2]  -> length_scale_bounds   [1e-2, 1e2]
    noise std  [1e-1, 1e3]  -> noise_level_bounds    [1e-2, 1e6]
(log-uniform in the variance = log-uniform in the std, so the random starts have the same law,
though not the same draws). Timing is wall-clock fit + predict(800, with std), median of
--repeats runs, BLAS limited to --threads threads (default 1: ARL's Eigen code is single-threaded).

Cross-checks: the LML of each side's optimum evaluated by the other implementation (they agree
when both compute the same likelihood), and the largest difference of the predicted means.

Usage:  sklearn_gp_compare.py --outdir DIR [--arl-binary build-bench/bin/gp_compare]
                              [--sizes 100 200 400] [--repeats 3] [--threads 1]
Without --arl-binary only the scikit-learn side runs.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
import warnings

import numpy as np

A = np.array([[1.0, 0.8, 0.6, 0.4, 0.2], [0.2, 0.4, 0.6, 0.8, 1.0]])
P = np.array([0.5, -0.3])
NOISE_STD = 20.0
DIM = 5
CANDIDATES = 800

# Natural-unit (std) bounds, as bench/synthetic_gp_data.h fitBounds().
BOUNDS = dict(min_signal_std=1e-1, max_signal_std=1e4, min_length_scale=1e-2,
              max_length_scale=1e2, min_noise_std=1e-1, max_noise_std=1e3)
RESTARTS = 4
SKIP_IF_SLOWER_THAN = 30.0  # seconds for one sklearn fit + predict: skip further sizes/repeats


def reward(o):
    return 1000.0 - 100.0 * np.linalg.norm(o @ A.T - P, axis=1)


def make_data(n_max, seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1.0, 1.0, size=(n_max, DIM))
    y = reward(x) + NOISE_STD * rng.standard_normal(n_max)
    test_rng = np.random.default_rng(seed + 1)
    x_test = test_rng.uniform(-1.0, 1.0, size=(CANDIDATES, DIM))
    return x, y, x_test


def write_csv(path, x, y=None):
    header = ",".join(f"o{i + 1}" for i in range(DIM)) + (",rating" if y is not None else "")
    data = x if y is None else np.column_stack([x, y])
    np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.17g")


def make_gpr(seed, restarts=RESTARTS):
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
    b = BOUNDS
    kernel = (ConstantKernel(1.0, (b["min_signal_std"] ** 2, b["max_signal_std"] ** 2))
              * RBF(1.0, (b["min_length_scale"], b["max_length_scale"]))
              + WhiteKernel(1.0, (b["min_noise_std"] ** 2, b["max_noise_std"] ** 2)))
    return GaussianProcessRegressor(kernel=kernel, n_restarts_optimizer=restarts,
                                    normalize_y=False, random_state=seed)


def sklearn_theta(signal_std, length_scale, noise_std):
    """sklearn's log-space theta [log var_c, log l, log noise_level] of natural-unit stds."""
    return np.log([signal_std ** 2, length_scale, noise_std ** 2])


def run_sklearn(x, y, x_test, seed, restarts):
    """One fit + predict; returns (gpr, predicted mean, predicted std, record)."""
    gpr = make_gpr(seed, restarts)
    evaluations = [0]
    lml_method = gpr.log_marginal_likelihood

    def counted(*a, **k):  # counts the optimiser's LML evaluations (fit's obj_func calls this)
        evaluations[0] += 1
        return lml_method(*a, **k)

    gpr.log_marginal_likelihood = counted
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        t0 = time.perf_counter()
        gpr.fit(x, y)
        t1 = time.perf_counter()
        mean, std = gpr.predict(x_test, return_std=True)
        t2 = time.perf_counter()
    del gpr.log_marginal_likelihood
    k = gpr.kernel_
    return gpr, mean, std, dict(
        impl="sklearn", n=len(y), seed=seed, seconds=t2 - t0, fit_seconds=t1 - t0,
        lml=float(gpr.log_marginal_likelihood_value_),
        evaluations=evaluations[0] - 1,  # fit evaluates the optimum once more for the value
        signal_std=float(np.sqrt(k.k1.k1.constant_value)),
        length_scale=float(k.k1.k2.length_scale), noise_std=float(np.sqrt(k.k2.noise_level)),
        convergence_warnings=sum("Convergence" in type(w.message).__name__ for w in caught))


def run(cmd):
    """Runs one gp_compare command; a failure stops the comparison with its stderr."""
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"gp_compare failed (exit {done.returncode}): {' '.join(cmd)}\n{done.stderr[-2000:]}")
    return done.stdout


def run_arl(binary, train_csv, test_csv, pred_csv, seed, restarts, repeats=1):
    cmd = [binary, f"--train={train_csv}", f"--test={test_csv}", f"--predictions={pred_csv}",
           f"--restarts={restarts}", f"--repeats={repeats}", f"--seed={seed}"]
    cmd += [f"--{k.replace('_', '-')}={v}" for k, v in BOUNDS.items()]
    return json.loads(run(cmd))


def arl_lml_at(binary, train_csv, s, l, z):
    return json.loads(run([binary, f"--train={train_csv}", f"--eval-theta={s!r},{l!r},{z!r}"]))["lml"]


def summarise(records):
    lmls = [r["lml"] for r in records]
    best = max(lmls)
    return dict(seconds=statistics.median(r["seconds"] for r in records),
                seconds_all=[r["seconds"] for r in records],
                lml_median=statistics.median(lmls), lml_best=best, lml_all=lmls,
                evaluations=statistics.median(r["evaluations"] for r in records),
                ms_per_evaluation=statistics.median(
                    1e3 * r["fit_seconds"] / max(r["evaluations"], 1) for r in records))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--outdir", required=True)
    ap.add_argument("--arl-binary")
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 200, 400])
    ap.add_argument("--seeds", type=int, default=5,
                    help="restart seeds per side for the 5-start fit (0 .. seeds-1)")
    ap.add_argument("--repeats", type=int, default=3,
                    help="timing repeats of the deterministic single-start fit")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--data-seed", type=int, default=2014)
    args = ap.parse_args()

    from threadpoolctl import threadpool_limits
    import sklearn
    os.makedirs(args.outdir, exist_ok=True)
    # One pool of max(1000, sizes) rows: train_<n> is its first n rows whatever --sizes lists.
    x_all, y_all, x_test = make_data(max([1000] + args.sizes), args.data_seed)
    test_csv = os.path.join(args.outdir, "test.csv")
    write_csv(test_csv, x_test)
    arl = args.arl_binary

    rows = []
    previous = None  # (n, seconds) of the last sklearn size, to skip sizes that would be too slow
    with threadpool_limits(limits=args.threads):
        for n in sorted(args.sizes):
            if previous and previous[1] * (n / previous[0]) ** 3 > SKIP_IF_SLOWER_THAN:
                print(f"skipping n={n}: one sklearn fit would take ~"
                      f"{previous[1] * (n / previous[0]) ** 3:.0f} s > {SKIP_IF_SLOWER_THAN:.0f} s",
                      file=sys.stderr)
                continue
            x, y = x_all[:n], y_all[:n]
            train_csv = os.path.join(args.outdir, f"train_{n}.csv")
            write_csv(train_csv, x, y)
            pred_csv = os.path.join(args.outdir, f"arl_predictions_{n}.csv")
            row = dict(n=n)

            # (1) 5 starts (from theta = 1 and 4 random), over restart seeds 0 .. seeds-1.
            sk_runs, arl_runs = [], []
            for seed in range(args.seeds):
                gpr, mean, std, rec = run_sklearn(x, y, x_test, seed, RESTARTS)
                sk_runs.append(rec)
                if arl:
                    arl_runs.append(run_arl(arl, train_csv, test_csv, pred_csv, seed, RESTARTS))
            row["sklearn_5starts"] = dict(summarise(sk_runs), runs=sk_runs)
            previous = (n, row["sklearn_5starts"]["seconds"])
            if arl:
                row["arl_5starts"] = dict(summarise(arl_runs), runs=arl_runs)

            # (2) One L-BFGS run from the same start theta = (1, 1, 1): both reach the same
            # optimum, so this is the comparison at equal LML. Median of `repeats` timings.
            sk_single = [run_sklearn(x, y, x_test, 0, 0) for _ in range(args.repeats)]
            gpr, mean, std, _ = sk_single[-1]
            row["sklearn_1start"] = summarise([r[3] for r in sk_single])
            if arl:
                a = run_arl(arl, train_csv, test_csv, pred_csv, 0, 0, repeats=args.repeats)
                row["arl_1start"] = dict(summarise([a]), signal_std=a["signal_std"],
                                         length_scale=a["length_scale"], noise_std=a["noise_std"])
                pred = np.loadtxt(pred_csv, delimiter=",", skiprows=1)
                sk = sk_single[-1][3]
                # Cross-checks: each side's optimum under the other's likelihood; predictions.
                row["sklearn_lml_at_arl_theta"] = float(gpr.log_marginal_likelihood(
                    sklearn_theta(a["signal_std"], a["length_scale"], a["noise_std"])))
                row["arl_lml_at_sklearn_theta"] = arl_lml_at(
                    arl, train_csv, sk["signal_std"], sk["length_scale"], sk["noise_std"])
                row["max_abs_mean_diff"] = float(np.max(np.abs(pred[:, 0] - mean)))
                # sklearn's predictive std includes the WhiteKernel noise; ARL's variance is latent.
                row["max_abs_std_diff"] = float(np.max(np.abs(
                    np.sqrt(pred[:, 1] + a["noise_std"] ** 2) - std)))
            rows.append(row)

    result = dict(sklearn_version=sklearn.__version__, numpy_version=np.__version__,
                  threads=args.threads, seeds=args.seeds, repeats=args.repeats, bounds=BOUNDS,
                  restarts=RESTARTS, rows=rows)
    with open(os.path.join(args.outdir, "results.json"), "w") as f:
        json.dump(result, f, indent=2)

    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}, BLAS threads "
          f"{args.threads}; wall-clock seconds of fit + predict {CANDIDATES} (with std)")
    print(f"\n(1) 5 starts (theta=1 + 4 random), median over restart seeds 0..{args.seeds - 1}; "
          "LML median / best; #best = seeds reaching the best LML either side found")
    head = (f"{'n':>5} | {'sk s':>7} {'sk LML med':>11} {'sk LML best':>11} {'#best':>5} | "
            f"{'ARL s':>7} {'ARL LML med':>11} {'ARL LML best':>12} {'#best':>5} | {'sk/ARL':>6}")
    print(head)
    print("-" * len(head))
    for r in rows:
        s = r["sklearn_5starts"]
        line = f"{r['n']:>5} | {s['seconds']:>7.3f} {s['lml_median']:>11.3f} {s['lml_best']:>11.3f} "
        best = max(s["lml_best"], r["arl_5starts"]["lml_best"]) if "arl_5starts" in r else s["lml_best"]
        hits = lambda lmls: sum(v > best - 1e-3 for v in lmls)
        line += f"{hits(s['lml_all']):>3}/{len(s['lml_all'])} | "
        if "arl_5starts" in r:
            a = r["arl_5starts"]
            line += (f"{a['seconds']:>7.3f} {a['lml_median']:>11.3f} {a['lml_best']:>12.3f} "
                     f"{hits(a['lml_all']):>3}/{len(a['lml_all'])} | {s['seconds'] / a['seconds']:>5.2f}x")
        print(line)
    print("\n(2) 1 start from theta = (1, 1, 1) on both sides (equal LML), median of "
          f"{args.repeats}; ms/eval = fit seconds per LML+gradient evaluation")
    head = (f"{'n':>5} | {'sk s':>7} {'sk LML':>10} {'evals':>5} {'ms/eval':>7} | "
            f"{'ARL s':>7} {'ARL LML':>10} {'evals':>5} {'ms/eval':>7} | {'sk/ARL':>6} | "
            f"{'skLML@ARLth':>11} {'ARLLML@skth':>11} {'max|dmu|':>8}")
    print(head)
    print("-" * len(head))
    for r in rows:
        s = r["sklearn_1start"]
        line = (f"{r['n']:>5} | {s['seconds']:>7.3f} {s['lml_best']:>10.3f} {s['evaluations']:>5.0f} "
                f"{s['ms_per_evaluation']:>7.2f} | ")
        if "arl_1start" in r:
            a = r["arl_1start"]
            line += (f"{a['seconds']:>7.3f} {a['lml_best']:>10.3f} {a['evaluations']:>5.0f} "
                     f"{a['ms_per_evaluation']:>7.2f} | {s['seconds'] / a['seconds']:>5.2f}x | "
                     f"{r['sklearn_lml_at_arl_theta']:>11.3f} {r['arl_lml_at_sklearn_theta']:>11.3f} "
                     f"{r['max_abs_mean_diff']:>8.2g}")
        print(line)
    print("\nbest theta found (signal std, length scale, noise std):")
    for r in rows:
        for side in ("sklearn_5starts", "arl_5starts"):
            if side in r:
                best = max(r[side]["runs"], key=lambda v: v["lml"])
                print(f"  n={r['n']:<4} {side.split('_')[0]:<8} ({best['signal_std']:.4g}, "
                      f"{best['length_scale']:.4g}, {best['noise_std']:.4g})  LML {best['lml']:.3f}")


if __name__ == "__main__":
    main()
