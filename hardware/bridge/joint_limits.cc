#include "hardware/bridge/joint_limits.h"

#include <cmath>
#include <sstream>

#include "hardware/bridge/frame_socket.h"

namespace arl::hw {

JointLimits limitsFrom(const pb::RobotInfo& info) {
  const int n = static_cast<int>(info.joints());
  auto need = [&](int size, const char* what) {
    if (size != n) {
      throw BridgeError(BridgeError::Kind::kProtocol, std::string("RobotInfo.") + what + " has " +
                                                          std::to_string(size) + " values for " +
                                                          std::to_string(n) + " joints");
    }
  };
  need(info.position_min_size(), "position_min");
  need(info.position_max_size(), "position_max");
  need(info.velocity_max_size(), "velocity_max");
  need(info.acceleration_max_size(), "acceleration_max");
  JointLimits l;
  l.position_min.assign(info.position_min().begin(), info.position_min().end());
  l.position_max.assign(info.position_max().begin(), info.position_max().end());
  l.velocity_max.assign(info.velocity_max().begin(), info.velocity_max().end());
  l.acceleration_max.assign(info.acceleration_max().begin(), info.acceleration_max().end());
  return l;
}

std::optional<std::string> checkTrajectory(const pb::JointTrajectory& t, const JointLimits& l) {
  const int n = static_cast<int>(t.joints());
  if (n != static_cast<int>(l.position_min.size())) {
    return "the trajectory has " + std::to_string(n) + " joints, the robot " +
           std::to_string(l.position_min.size());
  }
  if (n == 0 || t.positions_size() % n != 0 || t.velocities_size() != t.positions_size()) {
    return std::string("malformed trajectory: positions and velocities must be frames x joints");
  }
  if (!(t.time_step() > 0.0)) return std::string("malformed trajectory: time_step must be > 0");
  const int frames = t.positions_size() / n;
  auto violation = [&](const char* what, int joint, int frame, double value, double limit) {
    std::ostringstream s;
    s << what << " limit: joint " << joint << " at frame " << frame
      << " (t = " << frame * t.time_step() << " s) is " << value << ", the limit " << limit;
    return s.str();
  };
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < n; ++j) {
      const double q = t.positions(f * n + j), v = t.velocities(f * n + j);
      if (!std::isfinite(q) || !std::isfinite(v)) {
        return violation("finite-value", j, f, q, 0.0);
      }
      if (q < l.position_min[j]) return violation("position (min)", j, f, q, l.position_min[j]);
      if (q > l.position_max[j]) return violation("position (max)", j, f, q, l.position_max[j]);
      if (std::abs(v) > l.velocity_max[j]) return violation("velocity", j, f, v, l.velocity_max[j]);
      if (f > 0) {
        const double a = (v - t.velocities((f - 1) * n + j)) / t.time_step();
        if (std::abs(a) > l.acceleration_max[j]) {
          return violation("acceleration", j, f, a, l.acceleration_max[j]);
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace arl::hw
