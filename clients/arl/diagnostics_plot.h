// `arl plot --diagnostics DIR`: one seed's per-iteration diagnostics (diagnostics-K.csv, written
// by `arl experiment`) drawn as an SVG beside curves.svg, to see why a learner stalls: the length
// scale against the iteration's outcome spread, mu's range against the noise, mu's rank
// correlation with the truth, the sigma ratio of the last nomination against lambda (or, for a
// rule on the policy update, the rule's value against its threshold) with the reason each query
// loop stopped, REPS's eta and the effective sample size.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace arl {

// A diagnostics-K.csv as columns by name, in row order. Throws std::runtime_error naming the
// file and the line of a malformed row.
std::map<std::string, std::vector<std::string>> readDiagnosticsCsv(const std::string& path);

// The seeds with a diagnostics-K.csv in `dir`, ascending.
std::vector<int> diagnosedSeeds(const std::string& dir);

// What ended the run's query loops, drawn as a line: lambda on sigma(o+)/sqrt(beta) for an
// acquisition function, or a rule's threshold on its value u(o+) (WEIGHT_UNCERTAINTY, EPD),
// where lambda plays no part.
struct LoopThreshold {
  double value = 0.5;
  bool rule = false;
};

// Writes the figure for `seed` (0: the lowest seed in `dir`) to `out` (empty:
// DIR/diagnostics.svg, or DIR/diagnostics-K.svg for a seed asked for). Returns the path written.
std::string writeDiagnosticsSvg(const std::string& dir, int seed, const std::string& out,
                                const LoopThreshold& threshold);

}  // namespace arl
