#include "clients/expert/tty/terminal_drawing.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "services/wiring/config.h"
#include "sim/five_link/five_link_task.h"
#include "sim/via_point/via_point_task.h"

namespace arl {
namespace {

struct Point {
  double x, y;
};

// A character grid with equal scales on both axes (a terminal cell is about twice as tall as wide).
class Grid {
 public:
  Grid(int w, int h, const std::vector<Point>& all) : w_(w), h_(h), cells_(h, std::string(w, ' ')) {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const Point& p : all) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    }
    if (!std::isfinite(x0)) x0 = y0 = -1, x1 = y1 = 1;
    const double pad = 0.05 * std::max({x1 - x0, y1 - y0, 1e-6});
    x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
    scale_ = std::min((w - 1) / (x1 - x0), 2.0 * (h - 1) / (y1 - y0));
    ox_ = (w - 1 - scale_ * (x1 + x0)) / 2.0;
    oy_ = (h - 1 + 0.5 * scale_ * (y1 + y0)) / 2.0;
  }
  void put(Point p, char c) {
    const int col = static_cast<int>(std::lround(ox_ + scale_ * p.x));
    const int row = static_cast<int>(std::lround(oy_ - 0.5 * scale_ * p.y));
    if (col >= 0 && col < w_ && row >= 0 && row < h_) cells_[row][col] = c;
  }
  void line(Point a, Point b, char c) {
    const int n = 2 + static_cast<int>(scale_ * std::hypot(b.x - a.x, b.y - a.y));
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      put({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}, c);
    }
  }
  std::string str() const {
    std::string out = "  +" + std::string(w_, '-') + "+\n";
    for (const std::string& r : cells_) out += "  |" + r + "|\n";
    return out + "  +" + std::string(w_, '-') + "+\n";
  }

 private:
  int w_, h_;
  std::vector<std::string> cells_;
  double scale_ = 1.0, ox_ = 0.0, oy_ = 0.0;
};

std::vector<Point> path(const arl::dds::DisplayTrajectory& t) {
  std::vector<Point> out;
  for (std::size_t i = 0; i + 1 < t.end_effector().size(); i += 2) {
    out.push_back({t.end_effector()[i], t.end_effector()[i + 1]});
  }
  return out;
}

}  // namespace

std::string drawOutcome(const arl::dds::RewardQuery& q) {
  std::ostringstream out;
  double m = 0.0;
  for (double v : q.outcome()) m = std::max(m, std::abs(v));
  const int half = 20;
  for (std::size_t i = 0; i < q.outcome().size(); ++i) {
    const double v = q.outcome()[i];
    const int n = m > 0 ? static_cast<int>(std::lround(half * std::abs(v) / m)) : 0;
    std::string bar(2 * half + 1, ' ');
    bar[half] = '|';
    for (int k = 1; k <= n; ++k) bar[v < 0 ? half - k : half + k] = '=';
    out << "  o" << std::left << std::setw(3) << i + 1 << bar << "  " << std::setprecision(4) << v
        << "\n";
  }
  return out.str();
}

std::string drawRollout(const arl::dds::RewardQuery& q, int width, int height) {
  const arl::dds::DisplayTrajectory& t = q.trajectory();
  const std::vector<Point> ee = path(t);
  if (ee.empty()) return "  (this task sends no trajectory: judge it by its outcome)\n";
  std::unique_ptr<Task> task;
  try {
    task = makeTask(parseTaskConfig(q.task_config()));
  } catch (const std::exception&) {
  }
  std::vector<Point> all = ee;
  std::string legend = "  . path";
  if (const auto* arm = dynamic_cast<const FiveLinkTask*>(task.get())) {
    const FiveLinkOptions& o = arm->options();
    const std::size_t n = t.joint_count(), f = t.frame_count();
    std::vector<Point> joints{{0, 0}};
    if (n > 0 && f > 0 && t.joint_angles().size() >= f * n) {
      double a = 0, x = 0, y = 0;
      for (std::size_t j = 0; j < n; ++j) {
        a += t.joint_angles()[(f - 1) * n + j];
        x += o.link_length * std::cos(a), y += o.link_length * std::sin(a);
        joints.push_back({x, y});
      }
    }
    Eigen::VectorXd goal = o.goal.size() ? o.goal : o.start;
    if (goal.size() == 0) goal = Eigen::VectorXd::Zero(o.links);
    const Eigen::Vector2d g = arm->endEffector(goal);
    const std::size_t via =
        t.duration() > 0 ? std::min<std::size_t>(ee.size() - 1,
                                                 static_cast<std::size_t>(std::lround(
                                                     o.via_time / t.duration() * (ee.size() - 1))))
                         : 0;
    for (const Point& p : joints) all.push_back(p);
    all.push_back({o.target.x(), o.target.y()});
    all.push_back({g.x(), g.y()});
    Grid grid(width, height, all);
    for (std::size_t i = 1; i < ee.size(); ++i) grid.line(ee[i - 1], ee[i], '.');
    for (std::size_t j = 1; j < joints.size(); ++j) grid.line(joints[j - 1], joints[j], '#');
    for (const Point& p : joints) grid.put(p, 'o');
    grid.put(ee[via], '*');
    grid.put({g.x(), g.y()}, 'G');
    grid.put({o.target.x(), o.target.y()}, 'X');
    return grid.str() + legend + "   # arm at the end   * end effector at t = " +
           std::to_string(o.via_time).substr(0, 4) + " s   X via point   G goal\n";
  }
  if (const auto* via = dynamic_cast<const ViaPointTask*>(task.get())) {
    const ViaPointOptions& o = via->options();
    for (const auto& p : o.points) all.push_back({p.x(), p.y()});
    all.push_back({o.start.x(), o.start.y()});
    all.push_back({o.goal.x(), o.goal.y()});
    Grid grid(width, height, all);
    for (std::size_t i = 1; i < ee.size(); ++i) grid.line(ee[i - 1], ee[i], '.');
    for (double tv : o.times) {
      const auto k = static_cast<std::size_t>(
          std::lround(tv / std::max(1e-9, t.duration()) * (ee.size() - 1)));
      grid.put(ee[std::min(k, ee.size() - 1)], '*');
    }
    grid.put({o.start.x(), o.start.y()}, 'S');
    grid.put({o.goal.x(), o.goal.y()}, 'G');
    for (const auto& p : o.points) grid.put({p.x(), p.y()}, 'X');
    return grid.str() + legend + "   * position at the via time   X via point   S start   G goal\n";
  }
  Grid grid(width, height, all);
  for (std::size_t i = 1; i < ee.size(); ++i) grid.line(ee[i - 1], ee[i], '.');
  return grid.str() + legend + "\n";
}

}  // namespace arl
