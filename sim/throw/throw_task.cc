#include "sim/throw/throw_task.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/ode_world.h"
#include "sim/planar_arm.h"

namespace arl {
namespace {

constexpr double kGravity = 9.81;  // m/s^2, along -y

// The default wind-up (ThrowOptions::start): the upper arm raised, the forearm (with 3 links,
// forearm and hand) cocked forward; the hand within 2 cm of the same place with 2 and 3 links.
Eigen::VectorXd windUp(int links) {
  Eigen::VectorXd q(links);
  if (links == 2) {
    q << 1.4, -0.6;
  } else {
    q << 1.4, -0.3, -0.3;
  }
  return q;
}

// The landing of a ball with centre p and velocity v (flight time, x): the later root of
// y + v_y t - g t^2 / 2 = radius, or where it is after max_flight. A ball released at or below
// one radius lies on the ground already (there is no ground contact to bounce it).
struct Landing {
  double time = 0.0;
  double x = 0.0;
  bool capped = false;
};
Landing land(const Eigen::Vector2d& p, const Eigen::Vector2d& v, double radius, double max_flight) {
  Landing l;
  const double height = p.y() - radius;
  if (height > 0.0) {
    l.time = (v.y() + std::sqrt(v.y() * v.y() + 2.0 * kGravity * height)) / kGravity;
  }
  if (l.time > max_flight) {
    l.time = max_flight;
    l.capped = true;
  }
  l.x = p.x() + v.x() * l.time;
  return l;
}

}  // namespace

ThrowTask::ThrowTask(ThrowOptions options)
    : options_(std::move(options)),
      dmp_(options_.links, DmpParameters{options_.basis_functions, options_.duration}) {
  const int n = options_.links;
  if (n != 2 && n != 3) throw std::invalid_argument("throw: links must be 2 or 3");
  if (options_.link_lengths.size() == 0) {
    options_.link_lengths = Eigen::VectorXd::Constant(n, 1.0 / n);
  }
  if (options_.link_lengths.size() != n || !(options_.link_lengths.array() > 0.0).all()) {
    throw std::invalid_argument("throw: link_lengths need " + std::to_string(n) + " lengths > 0");
  }
  if (!(options_.link_mass > 0.0) || !(options_.ball_mass > 0.0) || !(options_.ball_radius > 0.0)) {
    throw std::invalid_argument("throw: link_mass, ball_mass and ball_radius must be > 0");
  }
  if (!(options_.kp > 0.0) || !(options_.max_torque > 0.0)) {
    throw std::invalid_argument("throw: kp and max_torque must be > 0");
  }
  if (!(options_.time_step > 0.0) || !(options_.duration > options_.time_step)) {
    throw std::invalid_argument("throw: need 0 < time_step < duration");
  }
  if (!(options_.release_min >= 0.0 && options_.release_min < options_.release_max &&
        options_.release_max <= options_.duration)) {
    throw std::invalid_argument("throw: need 0 <= release_min < release_max <= duration");
  }
  if (!(options_.max_flight > 0.0)) throw std::invalid_argument("throw: max_flight must be > 0");
  if (!(options_.context_min <= options_.context_max)) {
    throw std::invalid_argument("throw: need context_min <= context_max");
  }
  if (options_.start.size() == 0) options_.start = windUp(n);
  if (options_.goal.size() == 0) options_.goal = options_.start;
  if (options_.start.size() != n || options_.goal.size() != n) {
    throw std::invalid_argument("throw: start and goal need " + std::to_string(n) +
                                " joint angles");
  }
}

void ThrowTask::checkOmega(const Eigen::VectorXd& omega) const {
  if (omega.size() != parameterDim()) {
    throw std::invalid_argument("throw: omega has " + std::to_string(omega.size()) +
                                " parameters, expected " + std::to_string(parameterDim()) + " (" +
                                std::to_string(dmp_.parameterCount()) +
                                " DMP weights and the release)");
  }
}

Eigen::MatrixXd ThrowTask::jointPositions(const Eigen::VectorXd& q) const {
  const int n = options_.links;
  if (q.size() != n) {
    throw std::invalid_argument("throw: jointPositions needs " + std::to_string(n) +
                                " joint angles, got " + std::to_string(q.size()));
  }
  Eigen::MatrixXd points(n + 1, 2);
  Eigen::Vector2d p(0.0, options_.base_height);
  points.row(0) = p.transpose();
  double angle = 0.0;
  for (int i = 0; i < n; ++i) {
    angle += q[i];
    p += options_.link_lengths[i] * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    points.row(i + 1) = p.transpose();
  }
  return points;
}

double ThrowTask::releaseTime(const Eigen::VectorXd& omega) const {
  checkOmega(omega);
  // A logistic keeps every omega inside the range and is smooth in it; exploration of std 1
  // around 0 spans about the middle half of the range.
  const double w = omega[omega.size() - 1];
  return options_.release_min +
         (options_.release_max - options_.release_min) / (1.0 + std::exp(-w));
}

DmpTrajectory ThrowTask::desiredJoints(const Eigen::VectorXd& omega) const {
  checkOmega(omega);
  return dmp_.integrate(options_.start, options_.goal, omega.head(dmp_.parameterCount()),
                        options_.time_step);
}

double ThrowTask::reward(double landing_x, double basket) {
  // On the 0..1000 scale of the other tasks: a throw 10 m or more off scores 0, not -1500, so a
  // wild throw does not set the reward model's scale (signal std) for the throws near the basket.
  return std::max(0.0, 1000.0 - 100.0 * std::abs(landing_x - basket));
}

std::optional<double> ThrowTask::groundTruth(const Outcome& outcome) const {
  if (outcome.size() != outcomeDim()) {
    throw std::invalid_argument("throw: an outcome has " + std::to_string(outcomeDim()) +
                                " values, got " + std::to_string(outcome.size()));
  }
  return reward(outcome[0], options_.contextual ? outcome[1] : options_.basket_distance);
}

Rollout ThrowTask::execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                           std::uint64_t /*seed: the simulation is noise-free*/) const {
  return simulate(omega, context, nullptr);
}

Rollout ThrowTask::simulate(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                            ThrowState* state) const {
  checkOmega(omega);
  if (context.size() != contextDim()) {
    throw std::invalid_argument("throw: context has " + std::to_string(context.size()) +
                                " values, expected " + std::to_string(contextDim()) +
                                (options_.contextual ? " (the basket distance)" : ""));
  }
  const double basket = options_.contextual ? context[0] : options_.basket_distance;
  ensureOde();
  const int n = options_.links;
  const double dt = options_.time_step;
  const DmpTrajectory desired = desiredJoints(omega);
  const int dmp_steps = static_cast<int>(desired.position.rows()) - 1;
  const double release_time = releaseTime(omega);
  // The release lies between steps s_r and s_r + 1: the ball's state there is interpolated
  // between the two (both still held), so that the outcome is continuous in t_r.
  const int release_step = static_cast<int>(std::floor(release_time / dt));
  const double release_fraction = release_time / dt - release_step;

  const OdeWorld sim;
  dWorldSetGravity(sim.world(), 0, -kGravity, 0);
  // No collision space at all: the links pass through each other and the ground, the ball is
  // released in free space and its landing is computed against the plane y = 0, so no contact
  // can make a rollout depend on ODE's contact ordering.
  // The servo tracks the DMP exactly while the torque it needs stays below max_torque; the
  // ball's weight and inertia then change the throw only once the limit binds.
  PlanarArm arm(sim, options_.link_lengths, options_.link_mass, options_.start,
                Eigen::Vector2d(0.0, options_.base_height), options_.max_torque);
  const Eigen::Vector2d base = arm.startTip();
  // The ball, fixed at the hand: it loads the arm until the release.
  dBodyID ball = dBodyCreate(sim.world());
  {
    dMass mass;
    dMassSetSphereTotal(&mass, options_.ball_mass, options_.ball_radius);
    dBodySetMass(ball, &mass);
    dBodySetPosition(ball, base.x(), base.y(), 0.0);
  }
  dJointID grip = dJointCreateFixed(sim.world(), sim.joints());
  dJointAttach(grip, ball, arm.link(n - 1));
  dJointSetFixed(grip);

  std::vector<Eigen::VectorXd> joint_log;
  joint_log.reserve(static_cast<std::size_t>(dmp_steps) + 1);
  Eigen::Vector2d ball_position[2];
  Eigen::Vector2d ball_velocity[2];
  bool released = false;
  Landing landing;
  Eigen::Vector2d release_position = Eigen::Vector2d::Zero();
  Eigen::Vector2d release_velocity = Eigen::Vector2d::Zero();
  int last_step = dmp_steps;  // grows to the landing once the flight is known
  for (int s = 0;; ++s) {
    const Eigen::VectorXd& q = arm.sense();
    joint_log.push_back(q);
    if (!released && s >= release_step) {
      const dReal* p = dBodyGetPosition(ball);
      const dReal* v = dBodyGetLinearVel(ball);
      const int k = s - release_step;
      ball_position[k] = Eigen::Vector2d(p[0], p[1]);
      ball_velocity[k] = Eigen::Vector2d(v[0], v[1]);
      if (k == 1 || release_fraction == 0.0) {
        const double a = k == 1 ? release_fraction : 0.0;
        release_position = (1.0 - a) * ball_position[0] + a * ball_position[k];
        release_velocity = (1.0 - a) * ball_velocity[0] + a * ball_velocity[k];
        landing =
            land(release_position, release_velocity, options_.ball_radius, options_.max_flight);
        // The arm keeps running (its follow-through, then holding the goal) until the ball
        // lands, for the display; the outcome no longer depends on it.
        last_step = std::max(
            dmp_steps, static_cast<int>(std::ceil((release_time + landing.time) / dt - 1e-9)));
        dJointDisable(grip);
        dBodyDisable(ball);
        released = true;
      }
    }
    if (released && s >= last_step) break;
    // The five-link servo, the feed-forward the velocity over the coming step (see
    // five_link_task.cc); after the DMP it holds the DMP's last position.
    const bool moving = s < dmp_steps;
    arm.drive(moving ? Eigen::VectorXd(desired.velocity.row(s + 1).transpose())
                     : Eigen::VectorXd::Zero(n),
              desired.position.row(std::min(s, dmp_steps)).transpose(), options_.kp);
    dWorldStep(sim.world(), dt);
  }

  // The whole rollout: the DMP's movement, or longer, up to the landing.
  const double total = std::max(release_time + landing.time, dmp_steps * dt);
  Rollout out;
  out.outcome.resize(outcomeDim());
  out.outcome[0] = landing.x;
  if (options_.contextual) out.outcome[1] = basket;
  out.ground_truth = reward(landing.x, basket);
  // Display frames evenly spaced over the swing and the flight. A held ball is drawn at the
  // hand of the drawn joint angles (ODE's fixed joint holds it there to its constraint error,
  // far below what a display resolves), so a client can tell a held ball from a flying one.
  const int frames = kDisplayFrames;
  out.trajectory.duration = total;
  out.trajectory.joint_angles.resize(frames, n);
  out.trajectory.end_effector.resize(frames, 2);
  for (int f = 0; f < frames; ++f) {
    const double t = total * f / (frames - 1);
    const int s = std::min(static_cast<int>(std::lround(t / dt)), last_step);
    const Eigen::VectorXd& qs = joint_log[static_cast<std::size_t>(s)];
    out.trajectory.joint_angles.row(f) = qs.transpose();
    if (t < release_time) {
      out.trajectory.end_effector.row(f) = jointPositions(qs).row(n);
    } else {
      const double flight = std::min(t - release_time, landing.time);
      const Eigen::Vector2d p = release_position + release_velocity * flight +
                                Eigen::Vector2d(0.0, -0.5 * kGravity * flight * flight);
      out.trajectory.end_effector.row(f) = p.transpose();
    }
  }
  if (!out.outcome.allFinite() || !out.trajectory.joint_angles.allFinite()) {
    throw std::runtime_error("throw: the simulation diverged (non-finite state)");
  }
  if (state != nullptr) {
    state->release_time = release_time;
    state->release_position = release_position;
    state->release_velocity = release_velocity;
    state->landing_time = release_time + landing.time;
    state->landing_x = landing.x;
    state->capped = landing.capped;
  }
  return out;
}

Scene ThrowTask::scene(const Trajectory& trajectory) const {
  const int n = options_.links;
  const auto frames = trajectory.joint_angles.rows();
  if (trajectory.joint_angles.cols() != n || trajectory.end_effector.rows() != frames ||
      trajectory.end_effector.cols() != 2) {
    throw std::invalid_argument("throw: a trajectory needs frames x " + std::to_string(n) +
                                " joint angles and frames x 2 ball positions");
  }
  Scene s;
  s.title = "throwing a ball";
  s.x_axis = "x (m)";
  s.y_axis = "y (m)";
  s.duration = trajectory.duration;
  s.frames = static_cast<int>(frames);
  SceneChain arm{"arm", Eigen::MatrixXd(frames, 2 * (n + 1)), 0.05, ""};
  // The flight starts at the first frame whose ball is off the hand of the frame's joint
  // angles (held frames put it there exactly; see simulate()): the display trajectory does not
  // carry the release time.
  double flight_start = -1.0;
  for (Eigen::Index f = 0; f < frames; ++f) {
    const Eigen::MatrixXd points = jointPositions(trajectory.joint_angles.row(f).transpose());
    for (int k = 0; k <= n; ++k) arm.joints.block<1, 2>(f, 2 * k) = points.row(k);
    if (flight_start < 0.0 && (trajectory.end_effector.row(f) - points.row(n)).norm() > 1e-6) {
      flight_start = frames > 1 ? trajectory.duration * static_cast<double>(f) /
                                      static_cast<double>(frames - 1)
                                : 0.0;
    }
  }
  s.chains.push_back(std::move(arm));
  s.tracks.push_back({"ball", trajectory.end_effector, true, ""});
  double far = 0.0;
  if (options_.contextual) {
    // The episode's basket is its context, which the display trajectory does not carry:
    // drawing basket_distance would show a wrong basket, so there is none; the rating page
    // shows the context, and the landing point below shows where the ball went.
    far = options_.context_max;
  } else {
    SceneMarker basket;
    basket.shape = SceneMarker::Shape::kRing;
    basket.at = Eigen::Vector2d(options_.basket_distance, 0.0);
    basket.radius = 0.15;
    basket.label = "basket";
    s.markers.push_back(basket);
    far = options_.basket_distance;
  }
  if (frames > 0) {
    SceneMarker landing;
    landing.shape = SceneMarker::Shape::kCross;
    landing.at = Eigen::Vector2d(trajectory.end_effector(frames - 1, 0), 0.0);
    landing.label = "landing";
    landing.time = trajectory.duration;
    // Not the basket's red: the legend and the time line tell the two apart.
    landing.colour = "#bc4c00";
    s.markers.push_back(landing);
    far = std::max(far, landing.at.x());
  }
  ScenePath ground{"ground", Eigen::MatrixXd(2, 2), false, "", ""};
  ground.points << -0.5, 0.0, far + 0.5, 0.0;
  s.paths.push_back(std::move(ground));
  s.phases.push_back({"swing", 0.0});
  if (flight_start >= 0.0) s.phases.push_back({"flight", flight_start});
  s.outcome_names.push_back("landing x (m)");
  if (options_.contextual) s.outcome_names.push_back("basket (m)");
  // The arm's constants, for a reader that checks the drawn chain against the joint angles.
  s.parameters = {
      {"link_length", {options_.link_lengths.data(), options_.link_lengths.data() + n}},
      {"base_height", {options_.base_height}},
      {"ball_radius", {options_.ball_radius}}};
  return s;
}

Task::ContextRange ThrowTask::contextRange() const {
  if (!options_.contextual) return {};
  return {Eigen::VectorXd::Constant(1, options_.context_min),
          Eigen::VectorXd::Constant(1, options_.context_max)};
}

}  // namespace arl
