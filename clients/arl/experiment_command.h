// `arl experiment CONFIG --seeds N --out DIR [--set FRAGMENT]...`: the in-process experiment
// runner. Seeds run in parallel on the available cores (the algorithms themselves have no
// threads); each seed's results are a function of its configuration alone.
#pragma once

#include <string>
#include <vector>

#include "services/wiring/report.h"

namespace arl {

struct ExperimentCommand {
  std::string config;             // text-format ExperimentConfig; empty = built-in defaults
  std::vector<std::string> sets;  // fragments merged over it, in order
  int seeds = 1;
  int jobs = 0;  // 0 = one per core
  std::string out = "results/experiment";
  bool progress = true;  // a progress line, only on a terminal
};

int runExperimentCommand(const ExperimentCommand& command);

// `arl plot --out FILE DIR[=LABEL]...`: one line per experiment directory.
int runPlotCommand(const std::vector<std::string>& dirs, const std::string& out,
                   const std::string& title);

}  // namespace arl
