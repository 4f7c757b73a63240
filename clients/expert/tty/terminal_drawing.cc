#include "clients/expert/tty/terminal_drawing.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "clients/expert/query_scene.h"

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

namespace {

Point at(const Eigen::MatrixXd& m, Eigen::Index row, Eigen::Index col = 0) {
  return {m(row, col), m(row, col + 1)};
}

// The symbol of a marker: its shape, a ring by the initial of its legend ("G" goal, "S" start).
char symbol(const SceneMarker& m) {
  if (m.shape == SceneMarker::Shape::kPoint) return '*';
  if (m.shape == SceneMarker::Shape::kCross) return 'X';
  const std::string& name = m.legend.empty() ? m.label : m.legend;
  return name.empty() ? 'O' : static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
}

// Any task's scene in the grid, as the rollout ends: paths, tracks with their whole trail,
// objects as outlines, chains as lines with their joints, and the markers on top.
std::string drawScene(const Scene& s, int width, int height) {
  std::vector<Point> all;
  for (const ScenePath& p : s.paths)
    for (Eigen::Index i = 0; i < p.points.rows(); ++i) all.push_back(at(p.points, i));
  for (const SceneTrack& k : s.tracks)
    for (Eigen::Index i = 0; i < k.positions.rows(); ++i) all.push_back(at(k.positions, i));
  for (const SceneChain& c : s.chains) {
    if (c.joints.rows() == 0) continue;
    for (Eigen::Index j = 0; j + 1 < c.joints.cols(); j += 2)
      all.push_back(at(c.joints, c.joints.rows() - 1, j));
  }
  for (const SceneObject& o : s.objects) {
    if (o.centres.rows() == 0) continue;
    const Point c = at(o.centres, o.centres.rows() - 1);
    const double hx = o.shape == SceneObject::Shape::kBox ? o.half_size.x() : o.radius;
    const double hy = o.shape == SceneObject::Shape::kBox ? o.half_size.y() : o.radius;
    all.push_back({c.x - hx, c.y - hy});
    all.push_back({c.x + hx, c.y + hy});
  }
  for (const SceneMarker& m : s.markers) all.push_back({m.at.x(), m.at.y()});
  Grid grid(width, height, all);
  for (const ScenePath& p : s.paths)
    for (Eigen::Index i = 1; i < p.points.rows(); ++i)
      grid.line(at(p.points, i - 1), at(p.points, i), p.dashed ? ':' : '-');
  for (const SceneTrack& k : s.tracks)
    for (Eigen::Index i = 1; i < k.positions.rows(); ++i)
      grid.line(at(k.positions, i - 1), at(k.positions, i), '.');
  for (const SceneObject& o : s.objects) {
    if (o.centres.rows() == 0) continue;
    const Point c = at(o.centres, o.centres.rows() - 1);
    if (o.shape == SceneObject::Shape::kBox) {
      const double hx = o.half_size.x(), hy = o.half_size.y();
      const Point corners[4] = {
          {c.x - hx, c.y - hy}, {c.x + hx, c.y - hy}, {c.x + hx, c.y + hy}, {c.x - hx, c.y + hy}};
      for (int k = 0; k < 4; ++k) grid.line(corners[k], corners[(k + 1) % 4], '+');
    } else {
      for (int k = 0; k < 24; ++k) {
        const double a = 2.0 * 3.141592653589793 * k / 24;
        grid.put({c.x + o.radius * std::cos(a), c.y + o.radius * std::sin(a)}, '+');
      }
    }
  }
  for (const SceneChain& c : s.chains) {
    if (c.joints.rows() == 0) continue;
    const Eigen::Index last = c.joints.rows() - 1;
    for (Eigen::Index j = 2; j + 1 < c.joints.cols(); j += 2)
      grid.line(at(c.joints, last, j - 2), at(c.joints, last, j), '#');
    for (Eigen::Index j = 0; j + 1 < c.joints.cols(); j += 2) grid.put(at(c.joints, last, j), 'o');
  }
  for (const SceneMarker& m : s.markers) grid.put({m.at.x(), m.at.y()}, symbol(m));

  // The legend, one entry per kind of thing drawn.
  std::string legend;
  std::vector<std::string> seen;
  const auto add = [&](const std::string& entry) {
    if (std::find(seen.begin(), seen.end(), entry) != seen.end()) return;
    seen.push_back(entry);
    legend += "   " + entry;
  };
  for (const SceneTrack& k : s.tracks) add(". " + k.name);
  if (!s.chains.empty()) {
    std::string names;
    for (const SceneChain& c : s.chains) names += (names.empty() ? "" : ", ") + c.name;
    add("# " + names + " at the end");
  }
  for (const SceneObject& o : s.objects) {
    if (!o.label.empty()) add("+ " + o.label);
  }
  for (const SceneMarker& m : s.markers) {
    add(std::string(1, symbol(m)) + " " + (m.legend.empty() ? m.label : m.legend));
  }
  return grid.str() + " " + legend + "\n";
}

}  // namespace

std::string drawRollout(const arl::dds::RewardQuery& q, int width, int height) {
  const arl::dds::DisplayTrajectory& t = q.trajectory();
  const std::vector<Point> ee = path(t);
  if (ee.empty()) return "  (this task sends no trajectory: judge it by its outcome)\n";
  try {
    return drawScene(queryScene(q.task_config(), t).scene, width, height);
  } catch (const std::exception&) {
    // A task this client does not know: the end effector's path alone.
  }
  Grid grid(width, height, ee);
  for (std::size_t i = 1; i < ee.size(); ++i) grid.line(ee[i - 1], ee[i], '.');
  return grid.str() + "  . path\n";
}

}  // namespace arl
