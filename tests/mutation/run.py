#!/usr/bin/env python3
"""Mutation check of the learning core (issue 7, section 3): each mutation below is a bug that once
survived every test. For each, the script applies it to the source tree, rebuilds the unit tests,
runs them, and records which tests fail; then it restores the file. A mutation that no test
catches is reported as SURVIVED and the script exits 1.

Usage: tests/mutation/run.py SOURCE_DIR BUILD_DIR [NAME ...]
  SOURCE_DIR must be a git checkout with no uncommitted change to the mutated files (the script
  restores them with `git checkout`). BUILD_DIR: a configured build of it. Takes ~1 min per
  mutation on 2 cores (one library file recompiled, the unit tests relinked and run).
The service code has a list of its own that runs through main() here: tests/mutation/services.py."""
import pathlib
import re
import subprocess
import sys

# name, file, original text (must occur exactly once), mutated text, what the bug is
MUTATIONS = [
    ("incumbent-min", "services/reward_model/acquisition_algorithm.cc",
     "return model_.ratings().maxCoeff();", "return model_.ratings().minCoeff();",
     "the incumbent f(o*) taken as the worst rating"),
    ("best-mean-is-best-rating", "services/reward_model/acquisition_algorithm.cc",
     "return model_.predict(model_.outcomes()).mean.maxCoeff();",
     "return model_.ratings().maxCoeff();",
     "the kBestMean incumbent silently the best rating"),
    ("warm-start-by-mean", "services/reward_model/acquisition_algorithm.cc",
     "argmaxEligible(posterior.variance, unrated)", "argmaxEligible(posterior.mean, unrated)",
     "the warm start asks where the mean is largest, not the variance"),
    ("predictive-threshold-ignored", "services/reward_model/acquisition_algorithm.cc",
     "(options_.predictive_threshold ? beta : 0.0)", "0.0",
     "predictive_threshold has no effect"),
    ("hedge-credits-old-posterior", "services/reward_model/acquisition_algorithm.cc",
     "function_->observe(model_.predict(candidates_));", "function_->observe(posterior);",
     "GP-Hedge credits gains with the posterior before the rating"),
    ("fit-restarts-never-drawn", "services/reward_model/reward_model.cc",
     "    if (r > 0) {\n      for (int i = 0; i < np; ++i) {",
     "    if (false) {\n      for (int i = 0; i < np; ++i) {",
     "the hyperparameter fit's random restarts all start from the current point"),
    ("hedge-softmax-shift-min", "services/reward_model/gp_hedge.cc",
     "gains_.array() - gains_.maxCoeff()", "gains_.array() - gains_.minCoeff()",
     "GP-Hedge's softmax shifted by the smallest gain (overflows when gains are far apart)"),
    ("dmp-forcing-no-phase", "sim/dmp.cc",
     "k * x * (w.transpose() * basis(x))", "k * (w.transpose() * basis(x))",
     "the DMP forcing term without the phase factor x"),
    ("dmp-forcing-sign", "sim/dmp.cc",
     "k * x * (w.transpose() * basis(x))", "-k * x * (w.transpose() * basis(x))",
     "the DMP forcing term with its sign flipped"),
    ("dmp-phase-no-tau", "sim/dmp.cc",
     "std::exp(-parameters_.alpha_x * s * dt / tau)", "std::exp(-parameters_.alpha_x * s * dt)",
     "the phase ignores the duration tau"),
    ("dmp-transformation-no-tau", "sim/dmp.cc",
     "(parameters_.alpha_z * (parameters_.beta_z * (goal - y) - z) + forcing) / tau;",
     "(parameters_.alpha_z * (parameters_.beta_z * (goal - y) - z) + forcing);",
     "the transformation system ignores tau"),
    ("five-link-outcome-late", "sim/five_link_task.cc",
     "if (s == via_step) {", "if (s == via_step + 1) {",
     "the five-link outcome read one step after the via time"),
    ("servo-no-feed-forward", "sim/five_link_task.cc",
     "desired.velocity(s + 1, i) + options_.kp", "options_.kp",
     "the servo without velocity feed-forward"),
    ("servo-feed-forward-lags", "sim/five_link_task.cc",
     "desired.velocity(s + 1, i) + options_.kp", "desired.velocity(s, i) + options_.kp",
     "the feed-forward of this step's velocity, not the coming step's"),
    ("weighted-ml-normaliser", "services/policy_search/reps.cc",
     "std::max(1.0 - weights_.squaredNorm(), 1e-10)", "1.0",
     "the weighted-ML covariance without its (1 - sum w^2) normaliser"),
    ("reps-failure-accepted", "services/policy_search/reps.cc",
     "} catch (const nlopt::roundoff_limited&) {", "} catch (const std::runtime_error&) {",
     "a generic NLopt failure taken as convergence (a step from a point that is no solution)"),
    ("reuse-iterations-ignored", "services/policy_search/policy_search.cc",
     "> options_.reuse_iterations", "> 1", "reuse_iterations > 1 has no effect"),
]


def run(cmd, cwd=None):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)


def main(mutations=MUTATIONS, target=None, usage=__doc__):
    """Applies each of `mutations` in turn (all, or those named on the command line), rebuilding
    `target` (None: everything) and running `ctest -L unit`; prints the table, exits 1 if any
    mutation is not caught."""
    if len(sys.argv) < 3:
        sys.exit(usage)
    src, build = pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2]).resolve()
    wanted = set(sys.argv[3:])
    unknown = wanted - {m[0] for m in mutations}
    if unknown:
        sys.exit(f"unknown mutation(s): {', '.join(sorted(unknown))}")
    files = sorted({m[1] for m in mutations})
    dirty = run(["git", "status", "--porcelain", "--"] + files, cwd=src).stdout.strip()
    if dirty:
        sys.exit(f"{src}: uncommitted changes to mutated files:\n{dirty}")
    build_cmd = ["cmake", "--build", str(build), "-j2"] + (["--target", target] if target else [])
    test_cmd = ["ctest", "--test-dir", str(build), "-L", "unit", "-j2", "--timeout", "120"]
    baseline = run(build_cmd)
    if baseline.returncode != 0:
        sys.exit("the unmutated tree does not build:\n" + baseline.stdout[-3000:])
    if run(test_cmd).returncode != 0:
        sys.exit("the unit tests fail on the unmutated tree: fix that first")
    rows, survived = [], []
    for name, rel, old, new, what in mutations:
        if wanted and name not in wanted:
            continue
        path = src / rel
        text = path.read_text()
        if text.count(old) != 1:
            sys.exit(f"{name}: '{old}' occurs {text.count(old)} times in {rel}; update the list")
        path.write_text(text.replace(old, new))
        try:
            built = run(build_cmd)
            if built.returncode != 0:
                verdict, caught = "does not compile", []
            else:
                tested = run(test_cmd)
                caught = re.findall(r"^\s*\d+ - (\S+) \(", tested.stdout, re.M)
                verdict = "caught" if tested.returncode != 0 else "SURVIVED"
        finally:
            run(["git", "checkout", "--", rel], cwd=src)
        if verdict != "caught":
            survived.append(name)
        shown = ", ".join(caught[:4]) + (f" (+{len(caught) - 4} more)" if len(caught) > 4 else "")
        rows.append(f"| {name} | {what} | {verdict} | {shown} |")
        print(rows[-1], flush=True)
    run(build_cmd)  # leave the build matching the restored tree
    print("\n| mutation | bug | verdict | failing tests |\n|---|---|---|---|")
    print("\n".join(rows))
    if survived:
        print(f"\nnot caught: {', '.join(survived)}")
        sys.exit(1)


if __name__ == "__main__":
    main()
