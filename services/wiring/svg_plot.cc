#include "services/wiring/svg_plot.h"

#include <cmath>

namespace arl::svg {

double niceStep(double range) {
  const double raw = range / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * mag) return m * mag;
  }
  return 10.0 * mag;
}

void axes(std::ostringstream& s, const Panel& p, const std::string& xlabel,
          const std::string& ylabel) {
  s << "<rect x='" << p.x0 << "' y='" << p.y0 << "' width='" << p.w << "' height='" << p.h
    << "' fill='none' stroke='#333'/>\n";
  const double xs = niceStep(p.xmax - p.xmin), ys = niceStep(p.ymax - p.ymin);
  for (double x = std::ceil(p.xmin / xs) * xs; x <= p.xmax + 1e-9; x += xs) {
    s << "<line x1='" << p.px(x) << "' y1='" << p.y0 + p.h << "' x2='" << p.px(x) << "' y2='"
      << p.y0 + p.h + 5 << "' stroke='#333'/><text x='" << p.px(x) << "' y='" << p.y0 + p.h + 18
      << "' text-anchor='middle'>" << x << "</text>\n";
  }
  for (double y = std::ceil(p.ymin / ys) * ys; y <= p.ymax + 1e-9; y += ys) {
    s << "<line x1='" << p.x0 - 5 << "' y1='" << p.py(y) << "' x2='" << p.x0 + p.w << "' y2='"
      << p.py(y) << "' stroke='#ddd'/><text x='" << p.x0 - 8 << "' y='" << p.py(y) + 4
      << "' text-anchor='end'>" << (std::abs(y) < 1e-9 * ys ? 0.0 : y) << "</text>\n";
  }
  s << "<text x='" << p.x0 + p.w / 2 << "' y='" << p.y0 + p.h + 36 << "' text-anchor='middle'>"
    << xlabel << "</text>\n<text transform='translate(" << p.x0 - 48 << "," << p.y0 + p.h / 2
    << ") rotate(-90)' text-anchor='middle'>" << ylabel << "</text>\n";
}

void line(std::ostringstream& s, const Panel& p, const std::vector<double>& x,
          const std::vector<double>& y, const std::string& colour) {
  bool open = false;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      if (open) s << "'/>\n";
      open = false;
      continue;
    }
    if (!open) s << "<polyline fill='none' stroke='" << colour << "' stroke-width='2' points='";
    open = true;
    s << p.px(x[i]) << ',' << p.py(y[i]) << ' ';
  }
  if (open) s << "'/>\n";
}

}  // namespace arl::svg
