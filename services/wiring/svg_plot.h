// Small SVG plotting helpers shared by the curves (report.cc) and the diagnostics plot: a panel
// mapping data to pixels, its axes with round ticks, and a polyline.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace arl::svg {

struct Panel {
  double x0, y0, w, h;  // pixel box of the plot area
  double xmin, xmax, ymin, ymax;
  double px(double x) const { return x0 + (x - xmin) / (xmax - xmin) * w; }
  double py(double y) const { return y0 + h - (y - ymin) / (ymax - ymin) * h; }
};

// A round tick step for about five ticks over `range`.
double niceStep(double range);
void axes(std::ostringstream& s, const Panel& p, const std::string& xlabel,
          const std::string& ylabel);
// Points with a non-finite y break the line (a gap, not a jump to the axis).
void line(std::ostringstream& s, const Panel& p, const std::vector<double>& x,
          const std::vector<double>& y, const std::string& colour);

}  // namespace arl::svg
