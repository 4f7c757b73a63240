#include "clients/arl/diagnostics_plot.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "services/wiring/svg_plot.h"

namespace arl {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& s) {
  if (s == "nan" || s == "-nan" || s.empty()) return kNaN;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : kNaN;
  } catch (const std::exception&) {
    return kNaN;
  }
}

std::vector<double> column(const std::map<std::string, std::vector<std::string>>& csv,
                           const std::string& name, const std::string& path) {
  const auto it = csv.find(name);
  if (it == csv.end()) throw std::runtime_error(path + ": no column '" + name + "'");
  std::vector<double> v;
  for (const std::string& s : it->second) v.push_back(number(s));
  return v;
}

std::vector<double> log10Of(std::vector<double> v) {
  for (double& x : v) x = x > 0.0 ? std::log10(x) : kNaN;
  return v;
}

// The finite range of several series, padded; [-1, 1] if none is finite.
std::pair<double, double> range(const std::vector<std::vector<double>>& series) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : series) {
    for (double v : s) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(lo <= hi)) return {-1.0, 1.0};
  if (!(lo < hi)) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

struct Series {
  std::vector<double> y;
  std::string colour, label;
};

void panel(std::ostringstream& s, double x0, double y0, const std::vector<double>& x,
           const std::vector<Series>& series, const std::string& ylabel,
           std::pair<double, double> yrange = {kNaN, kNaN}) {
  std::vector<std::vector<double>> ys;
  for (const Series& v : series) ys.push_back(v.y);
  if (!std::isfinite(yrange.first)) yrange = range(ys);
  const double xmax = x.empty() ? 1.0 : std::max(1.0, x.back());
  const svg::Panel p{x0, y0, 360, 190, 0, xmax, yrange.first, yrange.second};
  svg::axes(s, p, "Iteration", ylabel);
  double lx = x0;
  for (const Series& v : series) {
    svg::line(s, p, x, v.y, v.colour);
    // The legend above the plot area, where no line can hide it.
    s << "<line x1='" << lx << "' y1='" << y0 - 10 << "' x2='" << lx + 18 << "' y2='" << y0 - 10
      << "' stroke='" << v.colour << "' stroke-width='2'/><text x='" << lx + 22 << "' y='" << y0 - 6
      << "' font-size='11'>" << v.label << "</text>\n";
    lx += 30 + 6.2 * static_cast<double>(v.label.size());
  }
}

const char* stopColour(const std::string& stop) {
  if (stop == "rated_argmax") return "#ff7f0e";
  if (stop == "threshold") return "#9467bd";
  if (stop == "budget") return "#7f7f7f";
  if (stop == "exhausted") return "#000000";
  if (stop == "settled") return "#2ca02c";
  return "#ffffff";
}

}  // namespace

std::map<std::string, std::vector<std::string>> readDiagnosticsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty (no header line)");
  const std::vector<std::string> header = split(line);
  std::map<std::string, std::vector<std::string>> csv;
  for (const std::string& h : header) csv[h];
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> fields = split(line);
    if (fields.size() != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " +
                               std::to_string(fields.size()) + " fields, the header has " +
                               std::to_string(header.size()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) csv[header[i]].push_back(fields[i]);
  }
  return csv;
}

std::vector<int> diagnosedSeeds(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": not an experiment folder");
  static const std::regex name("diagnostics-([0-9]+)\\.csv");
  std::vector<int> seeds;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (std::regex_match(file, m, name)) seeds.push_back(std::stoi(m[1]));
  }
  std::sort(seeds.begin(), seeds.end());
  return seeds;
}

std::string writeDiagnosticsSvg(const std::string& dir, int seed, const std::string& out,
                                const LoopThreshold& threshold) {
  const std::vector<int> seeds = diagnosedSeeds(dir);
  if (seeds.empty()) {
    throw std::runtime_error(dir +
                             ": no diagnostics-K.csv (a vanilla run has none; runs of `arl "
                             "experiment` write one per seed)");
  }
  const bool chosen = seed != 0;
  if (!chosen) seed = seeds.front();
  if (!std::count(seeds.begin(), seeds.end(), seed)) {
    std::string have;
    for (int s : seeds) have += (have.empty() ? "" : ", ") + std::to_string(s);
    throw std::runtime_error(dir + ": no diagnostics for seed " + std::to_string(seed) +
                             " (seeds: " + have + ")");
  }
  const std::string path = dir + "/diagnostics-" + std::to_string(seed) + ".csv";
  const auto csv = readDiagnosticsCsv(path);
  const std::vector<double> x = column(csv, "iteration", path);
  const std::vector<double> queries = column(csv, "queries", path);
  const std::vector<std::string>& stops = csv.at("stop");
  std::ostringstream s;
  s << std::setprecision(6);
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='960' height='930' "
       "font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n<text x='480' y='22' text-anchor='middle' font-size='15'>Diagnostics of "
    << dir << ", seed " << seed << ": " << (queries.empty() ? 0 : queries.back())
    << " queries</text>\n";
  panel(s, 90, 50, x,
        {{log10Of(column(csv, "length_scale", path)), "#1f77b4", "length scale"},
         {log10Of(column(csv, "outcome_spread", path)), "#d62728", "outcome spread"}},
        "log10, model units");
  panel(s, 570, 50, x,
        {{log10Of(column(csv, "mu_range", path)), "#1f77b4", "mu range (iteration)"},
         {log10Of(column(csv, "noise_std", path)), "#7f7f7f", "noise std"}},
        "log10, rating units");
  panel(s, 90, 330, x, {{column(csv, "rank_correlation", path), "#2ca02c", "Spearman(mu, truth)"}},
        "rank correlation", {-1.05, 1.05});
  const std::vector<double> line(x.size(),
                                 threshold.value > 0.0 ? std::log10(threshold.value) : kNaN);
  if (threshold.rule) {
    std::ostringstream label;
    label << "threshold " << threshold.value;
    panel(s, 570, 330, x,
          {{log10Of(column(csv, "sigma_ratio", path)), "#1f77b4", "sigma(o+)/sqrt(beta)"},
           {log10Of(column(csv, "utility", path)), "#ff7f0e", "u(o+) (rule)"},
           {line, "#9467bd", label.str()}},
          "log10");
  } else {
    panel(s, 570, 330, x,
          {{log10Of(column(csv, "sigma_ratio", path)), "#1f77b4", "sigma(o+)/sqrt(beta)"},
           {line, "#9467bd", "lambda"}},
          "log10");
  }
  panel(s, 90, 640, x, {{log10Of(column(csv, "eta", path)), "#8c564b", "REPS eta"}},
        "log10, rating units");
  panel(s, 570, 640, x,
        {{column(csv, "effective_samples", path), "#e377c2", "effective samples"},
         {column(csv, "asked", path), "#17becf", "queries this iteration"}},
        "count");
  // Why each query loop stopped: a strip of cells, one per iteration, under the sigma panel.
  const double xmax = x.empty() ? 1.0 : std::max(1.0, x.back());
  const double cell = 360.0 / (xmax + 1.0);
  for (std::size_t i = 0; i < x.size() && i < stops.size(); ++i) {
    s << "<rect x='" << 570 + x[i] / (xmax + 1.0) * 360.0 << "' y='566' width='"
      << std::max(cell, 1.0) << "' height='10' fill='" << stopColour(stops[i]) << "'><title>"
      << "iteration " << x[i] << ": " << stops[i] << "</title></rect>\n";
  }
  double lx = 570;
  for (const char* k : {"rated_argmax", "threshold", "settled", "budget", "exhausted"}) {
    s << "<rect x='" << lx << "' y='582' width='10' height='10' fill='" << stopColour(k)
      << "'/><text x='" << lx + 14 << "' y='591' font-size='11'>" << k << "</text>\n";
    lx += 22 + 6.5 * static_cast<double>(std::string(k).size());
  }
  s << "<text x='480' y='910' text-anchor='middle' font-size='11' fill='#555'>The strip under "
       "the sigma panel: why each iteration's query loop stopped.</text>\n</svg>\n";
  const std::string target = !out.empty()
                                 ? out
                                 : dir + (chosen ? "/diagnostics-" + std::to_string(seed) + ".svg"
                                                 : std::string("/diagnostics.svg"));
  std::ofstream file(target);
  if (!(file << s.str()) || !file.flush()) throw std::runtime_error(target + ": write failed");
  return target;
}

}  // namespace arl
