// Standard normal density and distribution function, for the acquisition functions.
#pragma once

#include <cmath>

namespace arl {

inline double normalPdf(double x) { return 0.3989422804014327 * std::exp(-0.5 * x * x); }
inline double normalCdf(double x) { return 0.5 * std::erfc(-x * 0.7071067811865476); }

}  // namespace arl
