#include "clients/arl/scene_svg.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

namespace arl {
namespace {

constexpr double kWidth = 800, kHeight = 600;
constexpr double kLeft = 60, kRight = 20, kTop = 40, kBottom = 120;  // the plot's margins (px)

std::string orDefault(const std::string& colour, const char* fallback) {
  return colour.empty() ? fallback : colour;
}

// XML-escaped text for labels (task names carry "×", "&" would break the file).
std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// World -> SVG with equal scales on both axes, fitted to every point drawn.
class Frame {
 public:
  explicit Frame(const std::vector<Eigen::Vector2d>& all) {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const Eigen::Vector2d& p : all) {
      if (!p.allFinite()) continue;
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()),
      y1 = std::max(y1, p.y());
    }
    if (!std::isfinite(x0)) x0 = y0 = -1, x1 = y1 = 1;
    const double pad = 0.05 * std::max({x1 - x0, y1 - y0, 1e-6});
    x0_ = x0 - pad, x1_ = x1 + pad, y0_ = y0 - pad, y1_ = y1 + pad;
    const double w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
    scale_ = std::min(w / (x1_ - x0_), h / (y1_ - y0_));
    ox_ = kLeft + (w - scale_ * (x1_ - x0_)) / 2 - scale_ * x0_;
    oy_ = kTop + (h + scale_ * (y1_ - y0_)) / 2 + scale_ * y0_;
    // The range the box shows (wider than the data along one axis, the scales being equal):
    // what the axes' end labels must read.
    x0_ = (kLeft - ox_) / scale_, x1_ = (kLeft + w - ox_) / scale_;
    y0_ = (oy_ - kTop - h) / scale_, y1_ = (oy_ - kTop) / scale_;
  }
  double x(double wx) const { return ox_ + scale_ * wx; }
  double y(double wy) const { return oy_ - scale_ * wy; }
  double scale() const { return scale_; }
  double x0() const { return x0_; }
  double x1() const { return x1_; }
  double y0() const { return y0_; }
  double y1() const { return y1_; }

 private:
  double x0_, x1_, y0_, y1_, scale_ = 1, ox_ = 0, oy_ = 0;
};

std::string polyline(const Frame& f, const Eigen::MatrixXd& rows, Eigen::Index row,
                     bool per_row_points) {
  // per_row_points: the points are the rows (n x 2); else row `row` holds x0 y0 x1 y1 ...
  std::ostringstream s;
  s << std::setprecision(6);
  if (per_row_points) {
    for (Eigen::Index i = 0; i < rows.rows(); ++i)
      s << (i ? " " : "") << f.x(rows(i, 0)) << "," << f.y(rows(i, 1));
  } else {
    for (Eigen::Index j = 0; j + 1 < rows.cols(); j += 2)
      s << (j ? " " : "") << f.x(rows(row, j)) << "," << f.y(rows(row, j + 1));
  }
  return s.str();
}

}  // namespace

std::string sceneSvg(const Scene& scene, const Eigen::VectorXd& outcome, const std::string& title) {
  std::vector<Eigen::Vector2d> all;
  for (const ScenePath& p : scene.paths)
    for (Eigen::Index i = 0; i < p.points.rows(); ++i) all.push_back(p.points.row(i).transpose());
  for (const SceneTrack& k : scene.tracks)
    for (Eigen::Index i = 0; i < k.positions.rows(); ++i)
      all.push_back(k.positions.row(i).transpose());
  for (const SceneChain& c : scene.chains)
    for (Eigen::Index i = 0; i < c.joints.rows(); ++i)
      for (Eigen::Index j = 0; j + 1 < c.joints.cols(); j += 2)
        all.emplace_back(c.joints(i, j), c.joints(i, j + 1));
  for (const SceneObject& o : scene.objects) {
    const Eigen::Vector2d h =
        o.shape == SceneObject::Shape::kBox ? o.half_size : Eigen::Vector2d(o.radius, o.radius);
    for (Eigen::Index i = 0; i < o.centres.rows(); ++i) {
      all.push_back(o.centres.row(i).transpose() - h);
      all.push_back(o.centres.row(i).transpose() + h);
    }
  }
  for (const SceneMarker& m : scene.markers) {
    all.push_back(m.at - Eigen::Vector2d::Constant(m.radius));
    all.push_back(m.at + Eigen::Vector2d::Constant(m.radius));
  }
  const Frame f(all);
  std::ostringstream s;
  s << std::setprecision(6) << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth
    << "' height='" << kHeight << "' font-family='sans-serif' font-size='12'>\n"
    << "<rect width='100%' height='100%' fill='white'/>\n"
    << "<text class='title' x='" << kWidth / 2 << "' y='24' text-anchor='middle' font-size='15'>"
    << esc(title) << "</text>\n";
  // The plot's box with its world range, and the axes' names.
  const double bx0 = kLeft, by0 = kTop, bx1 = kWidth - kRight, by1 = kHeight - kBottom;
  s << "<rect x='" << bx0 << "' y='" << by0 << "' width='" << bx1 - bx0 << "' height='" << by1 - by0
    << "' fill='none' stroke='#d5dae0'/>\n"
    << "<text class='axis' x='" << (bx0 + bx1) / 2 << "' y='" << by1 + 18
    << "' text-anchor='middle'>" << esc(scene.x_axis) << "</text>\n"
    << "<text class='axis' transform='translate(" << bx0 - 36 << "," << (by0 + by1) / 2
    << ") rotate(-90)' text-anchor='middle'>" << esc(scene.y_axis) << "</text>\n"
    << "<text x='" << bx0 << "' y='" << by1 + 18 << "' fill='#69727d'>" << std::setprecision(3)
    << f.x0() << "</text><text x='" << bx1 << "' y='" << by1 + 18
    << "' text-anchor='end' fill='#69727d'>" << f.x1() << "</text>\n"
    << "<text x='" << bx0 - 4 << "' y='" << by1 << "' text-anchor='end' fill='#69727d'>" << f.y0()
    << "</text><text x='" << bx0 - 4 << "' y='" << by0 + 10 << "' text-anchor='end' fill='#69727d'>"
    << f.y1() << "</text>\n"
    << std::setprecision(6);

  for (const ScenePath& p : scene.paths) {
    const std::string colour = orDefault(p.colour, "#9aa4ae");
    s << "<polyline class='path' fill='none' stroke='" << colour << "' stroke-width='1.5'"
      << (p.dashed ? " stroke-dasharray='4 4'" : "") << " points='"
      << polyline(f, p.points, 0, true) << "'/>\n";
    if (!p.label.empty() && p.points.rows() > 0) {
      const auto last = p.points.rows() - 1;
      s << "<text x='" << f.x(p.points(last, 0)) + 6 << "' y='" << f.y(p.points(last, 1)) + 4
        << "' fill='" << colour << "'>" << esc(p.label) << "</text>\n";
    }
  }
  // Objects at their first frame (faint) and their last.
  for (const SceneObject& o : scene.objects) {
    const std::string colour = orDefault(o.colour, "#9a6700");
    const Eigen::Index n = o.centres.rows();
    for (Eigen::Index i : {Eigen::Index{0}, n - 1}) {
      if (n == 0 || (i == 0 && n == 1)) continue;
      const bool last = i == n - 1;
      const double cx = f.x(o.centres(i, 0)), cy = f.y(o.centres(i, 1));
      s << "<g class='object' opacity='" << (last ? 1.0 : 0.3) << "'>";
      if (o.shape == SceneObject::Shape::kBox) {
        const double w = 2 * o.half_size.x() * f.scale(), h = 2 * o.half_size.y() * f.scale();
        s << "<rect x='" << cx - w / 2 << "' y='" << cy - h / 2 << "' width='" << w << "' height='"
          << h << "'";
      } else {
        s << "<circle cx='" << cx << "' cy='" << cy << "' r='" << o.radius * f.scale() << "'";
      }
      s << " stroke='" << colour << "' stroke-width='1.5' fill='" << (o.filled ? colour : "none")
        << "' fill-opacity='" << (o.filled ? o.fill_opacity : 0.0) << "'/></g>\n";
    }
  }
  // Chains at up to 10 frames spread over the rollout, from light to dark, the last solid.
  for (const SceneChain& c : scene.chains) {
    const Eigen::Index n = c.joints.rows();
    if (n == 0) continue;
    const std::string colour = orDefault(c.colour, "#3b4450");
    const double width = c.width > 0 ? std::max(2.0, c.width * f.scale()) : 4.0;
    const Eigen::Index shown = std::min<Eigen::Index>(n, 10);
    for (Eigen::Index k = 0; k < shown; ++k) {
      const Eigen::Index i = shown > 1 ? k * (n - 1) / (shown - 1) : n - 1;
      const double opacity = shown > 1 ? 0.12 + 0.88 * static_cast<double>(k) / (shown - 1) : 1;
      s << "<polyline class='chain' fill='none' stroke='" << colour << "' stroke-width='" << width
        << "' stroke-linecap='round' stroke-linejoin='round' opacity='" << opacity << "' points='"
        << polyline(f, c.joints, i, false) << "'/>\n";
    }
  }
  for (const SceneTrack& k : scene.tracks) {
    if (k.positions.rows() == 0) continue;
    const std::string colour = orDefault(k.colour, "#1f6feb");
    const auto last = k.positions.rows() - 1;
    s << "<polyline class='track' fill='none' stroke='" << colour << "' stroke-width='2' points='"
      << polyline(f, k.positions, 0, true) << "'/>\n<circle cx='" << f.x(k.positions(last, 0))
      << "' cy='" << f.y(k.positions(last, 1)) << "' r='4' fill='" << colour << "'/>\n";
  }
  for (const SceneForce& force : scene.forces) {
    if (force.at.rows() == 0 || force.outcome_index >= outcome.size()) continue;
    const auto last = force.at.rows() - 1;
    const double v = outcome[force.outcome_index];
    s << "<circle class='force' cx='" << f.x(force.at(last, 0)) << "' cy='"
      << f.y(force.at(last, 1)) << "' r='" << 3 + 2 * std::sqrt(std::max(0.0, v)) << "' fill='"
      << orDefault(force.colour, "#cf222e") << "' opacity='0.6'/>\n";
  }
  for (const SceneMarker& m : scene.markers) {
    const std::string colour = orDefault(m.colour, "#cf222e");
    const double x = f.x(m.at.x()), y = f.y(m.at.y());
    s << "<g class='marker' stroke='" << colour << "' fill='" << colour << "' stroke-width='2'>";
    if (m.shape == SceneMarker::Shape::kCross) {
      s << "<path d='M" << x - 6 << "," << y - 6 << "L" << x + 6 << "," << y + 6 << "M" << x + 6
        << "," << y - 6 << "L" << x - 6 << "," << y + 6 << "'/>";
    } else if (m.shape == SceneMarker::Shape::kRing) {
      s << "<circle cx='" << x << "' cy='" << y << "' r='"
        << (m.radius > 0 ? std::max(4.0, m.radius * f.scale()) : 6.0) << "' fill='none'/>";
    } else {
      s << "<circle cx='" << x << "' cy='" << y << "' r='3.5'/>";
    }
    s << "<text x='" << x + 9 << "' y='" << y - 7 << "' stroke='none'>" << esc(m.label)
      << "</text></g>\n";
  }
  // Below the plot: the outcome in the task's names and units, and the phases.
  double ty = by1 + 42;
  for (std::size_t i = 0; i < scene.outcome_names.size(); ++i) {
    s << "<text class='outcome' x='" << bx0 + 260 * (i % 3) << "' y='" << ty + 16 * (i / 3) << "'>"
      << esc(scene.outcome_names[i]);
    if (static_cast<Eigen::Index>(i) < outcome.size()) {
      s << " = " << std::setprecision(4) << outcome[static_cast<Eigen::Index>(i)]
        << std::setprecision(6);
    }
    s << "</text>\n";
  }
  ty += 16 * ((scene.outcome_names.size() + 2) / 3) + 6;
  if (!scene.phases.empty()) {
    std::string phases = "phases:";
    for (const auto& [name, from] : scene.phases)
      phases += " " + name + " (" + sceneNumber(from) + " s)";
    s << "<text class='phases' x='" << bx0 << "' y='" << ty << "' fill='#69727d'>" << esc(phases)
      << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace arl
