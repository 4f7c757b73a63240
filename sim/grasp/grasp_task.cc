#include "sim/grasp/grasp_task.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "sim/ode_world.h"

namespace arl {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr int kFingers = 3;
constexpr int kLinks = 3;
constexpr double kLinkLength[kLinks] = {0.030, 0.025, 0.020};
constexpr double kLinkMass[kLinks] = {0.030, 0.020, 0.015};
constexpr double kLinkRadius = 0.006;
constexpr double kPalmBottom = 0.083;  // m above the table
constexpr double kPalmWidthX = 0.10, kPalmWidthY = 0.12, kPalmThickness = 0.02;  // m
constexpr double kFingerX[kFingers] = {0.025, -0.025, 0.0};
constexpr double kFingerY[kFingers] = {0.045, 0.045, -0.045};
// Timeline, seconds.
constexpr double kRamp = 0.4;    // targets ramp from open to omega's
constexpr double kClose = 0.6;   // then the wrist lifts
constexpr double kLift = 0.5;    // lift duration
constexpr double kHold = 0.5;    // after the shake
constexpr double kWindow = 0.4;  // features: mean over the last kWindow

// What a geom is, kept in its user data, for the collision filter and the force sums.
struct GeomTag {
  enum Kind { kTable, kPalm, kFinger, kObject } kind = kTable;
  int finger = -1;
};

// One simulation: an ODE world (whose joint group holds this step's contacts) and a space.
class GraspWorld {
 public:
  GraspWorld() : space_(dSimpleSpaceCreate(nullptr)) {  // simple: a fixed, reproducible pair order
    if (!space_) throw std::runtime_error("ODE: allocation failed");
  }
  ~GraspWorld() { dSpaceDestroy(space_); }  // destroys its geoms
  GraspWorld(const GraspWorld&) = delete;
  GraspWorld& operator=(const GraspWorld&) = delete;

  dWorldID world() const { return ode_.world(); }
  dSpaceID space() const { return space_; }
  dJointGroupID contacts() const { return ode_.joints(); }

 private:
  OdeWorld ode_;
  dSpaceID space_;
};

struct Contacts {
  GraspWorld* sim = nullptr;
  // Feedback of this step's finger-object contacts (a deque: addresses stay valid).
  std::deque<dJointFeedback> feedback;
  std::vector<std::pair<int, bool>> owner;  // finger, whether the finger is body 1
};

void nearCallback(void* data, dGeomID a, dGeomID b) {
  auto* c = static_cast<Contacts*>(data);
  const auto* ta = static_cast<const GeomTag*>(dGeomGetData(a));
  const auto* tb = static_cast<const GeomTag*>(dGeomGetData(b));
  const bool hand_a = ta->kind == GeomTag::kPalm || ta->kind == GeomTag::kFinger;
  const bool hand_b = tb->kind == GeomTag::kPalm || tb->kind == GeomTag::kFinger;
  // The hand does not collide with itself (palm-finger, links of one finger); fingers of
  // different fingers may touch.
  if (hand_a && hand_b) {
    if (ta->kind == GeomTag::kPalm || tb->kind == GeomTag::kPalm) return;
    if (ta->finger == tb->finger) return;
  }
  if (ta->kind == GeomTag::kTable && tb->kind == GeomTag::kTable) return;
  if ((ta->kind == GeomTag::kTable && tb->kind == GeomTag::kPalm) ||
      (tb->kind == GeomTag::kTable && ta->kind == GeomTag::kPalm)) {
    return;
  }
  constexpr int kMax = 6;
  dContact contact[kMax];
  const int n = dCollide(a, b, kMax, &contact[0].geom, sizeof(dContact));
  const bool on_object = ta->kind == GeomTag::kObject || tb->kind == GeomTag::kObject;
  const bool finger_object =
      on_object && (ta->kind == GeomTag::kFinger || tb->kind == GeomTag::kFinger);
  for (int i = 0; i < n; ++i) {
    dSurfaceParameters& s = contact[i].surface;
    // Approx1: friction proportional to the normal force (without it mu is a force cap).
    s.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    s.mu = finger_object ? 1.0 : 0.5;
    // A contact of stiffness 1e5 N/m and damping 100 N s/m at 1 ms.
    s.soft_erp = 0.5;
    s.soft_cfm = 0.005;
    dJointID j = dJointCreateContact(c->sim->world(), c->sim->contacts(), &contact[i]);
    dJointAttach(j, dGeomGetBody(contact[i].geom.g1), dGeomGetBody(contact[i].geom.g2));
    if (finger_object) {
      c->feedback.emplace_back();
      dJointSetFeedback(j, &c->feedback.back());
      const bool finger_first = ta->kind == GeomTag::kFinger;
      c->owner.emplace_back(finger_first ? ta->finger : tb->finger, finger_first);
    }
  }
}

double smoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double rotationAngleDegrees(const dReal* r0, const dReal* r1) {
  // Angle of R0^T R1: acos((trace - 1) / 2). ODE matrices are 3x4 row-major.
  double trace = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) trace += r0[k * 4 + i] * r1[k * 4 + i];
  }
  return std::acos(std::clamp((trace - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / kPi;
}

}  // namespace

GraspHandGeometry graspHandGeometry() {
  GraspHandGeometry g;
  for (int f = 0; f < kFingers; ++f) {
    g.finger_x[f] = kFingerX[f];
    g.finger_y[f] = kFingerY[f];
  }
  for (int l = 0; l < kLinks; ++l) g.link_length[l] = kLinkLength[l];
  g.link_radius = kLinkRadius;
  g.palm_bottom = kPalmBottom;
  g.palm_size = Eigen::Vector3d(kPalmWidthX, kPalmWidthY, kPalmThickness);
  g.force_window = kWindow;
  return g;
}

double GraspTask::duration() const {
  return kClose + kLift + 2.0 * options_.shake_duration + kHold;
}

std::vector<std::pair<std::string, double>> GraspTask::phases() const {
  return {{"closing", 0.0},
          {"lifting", kClose},
          {"shaking", kClose + kLift},
          {"holding", kClose + kLift + 2.0 * options_.shake_duration}};
}

Eigen::Vector3d GraspTask::palmPosition(double t) const {
  const GraspOptions& o = options_;
  const double shake_start = kClose + kLift;
  const double hold_start = shake_start + 2.0 * o.shake_duration;
  Eigen::Vector3d p(0, 0, kPalmBottom + kPalmThickness / 2);
  p.z() += o.lift_height * smoothStep((t - kClose) / kLift);
  const double w = 2.0 * kPi * o.shake_frequency;
  if (t >= shake_start && t < shake_start + o.shake_duration) {
    p.x() += o.shake_amplitude * std::sin(w * (t - shake_start));
  } else if (t >= shake_start + o.shake_duration && t < hold_start) {
    p.y() += o.shake_amplitude * std::sin(w * (t - shake_start - o.shake_duration));
  }
  return p;
}

int graspLabel(double ground_truth) {
  if (ground_truth < -400.0) return -1;
  if (ground_truth < 500.0) return 0;
  return 1;
}

double handCodedGraspReward(const Outcome& forces, double target_total_force) {
  return 1000.0 - 100.0 * std::abs(forces.head(3).sum() - target_total_force);
}

GraspTask::GraspTask(GraspOptions options) : options_(std::move(options)) {
  const auto& o = options_;
  for (int j = 0; j < kLinks; ++j) {
    if (!(o.joint_min[j] < o.joint_max[j])) {
      throw std::invalid_argument("grasp: joint_min must be below joint_max for every joint");
    }
  }
  if (!(o.box_size.minCoeff() > 0.0) || !(o.box_mass > 0.0) || !(o.pestle_mass > 0.0) ||
      !(o.pestle_length > 0.0) || !(o.pestle_thin_radius > 0.0) || !(o.pestle_thick_radius > 0.0)) {
    throw std::invalid_argument("grasp: object sizes and masses must be > 0");
  }
  if (!(o.gain_scale > 0.0)) throw std::invalid_argument("grasp: gain_scale must be > 0");
  if (!(o.time_step > 0.0 && o.time_step <= 0.01)) {
    throw std::invalid_argument("grasp: time_step must be in (0, 0.01]");
  }
  if (!(o.shake_amplitude >= 0.0) || !(o.shake_frequency > 0.0) || !(o.shake_duration >= 0.0) ||
      !(o.lift_height > 0.0) || !(o.upright_degrees > 0.0)) {
    throw std::invalid_argument("grasp: shake, lift and upright_degrees must be positive");
  }
  if (o.failure) {
    if (o.failure->finger < 0 || o.failure->finger >= kFingers || o.failure->joint < 0 ||
        o.failure->joint >= kLinks) {
      throw std::invalid_argument("grasp: failure names finger 0..2 and joint 0..2");
    }
  }
}

std::string GraspTask::name() const {
  return options_.object == GraspObject::kBox ? "grasp_box" : "grasp_pestle";
}

Eigen::VectorXd GraspTask::jointTargets(const Eigen::VectorXd& omega) const {
  if (omega.size() != parameterDim()) {
    throw std::invalid_argument("grasp: omega has " + std::to_string(omega.size()) +
                                " values, the hand 9 joint targets");
  }
  Eigen::VectorXd q(9);
  for (int i = 0; i < 9; ++i) {
    const int j = i % kLinks;
    const double lo = options_.joint_min[j], hi = options_.joint_max[j];
    q[i] = lo + (hi - lo) / (1.0 + std::exp(-omega[i]));
  }
  return q;
}

Eigen::VectorXd GraspTask::omegaFor(const Eigen::VectorXd& targets) const {
  if (targets.size() != 9) throw std::invalid_argument("grasp: omegaFor needs 9 joint targets");
  Eigen::VectorXd w(9);
  for (int i = 0; i < 9; ++i) {
    const int j = i % kLinks;
    const double lo = options_.joint_min[j], hi = options_.joint_max[j];
    const double u = (targets[i] - lo) / (hi - lo);
    if (!(u > 0.0 && u < 1.0)) {
      throw std::invalid_argument("grasp: target " + std::to_string(i) + " outside its range");
    }
    w[i] = std::log(u / (1.0 - u));
  }
  return w;
}

double GraspTask::grade(const GraspState& s) const {
  const double lifted = std::clamp(s.lift / options_.lift_height, 0.0, 1.0);
  if (lifted < 0.5) return -1000.0 + 300.0 * lifted / 0.5;  // failed: not lifted, or dropped
  const double u = options_.upright_degrees;
  if (s.rotation > u) {  // stable but rotated
    return 300.0 - 400.0 * std::clamp((s.rotation - u) / (90.0 - u), 0.0, 1.0);
  }
  return 1000.0 - 300.0 * s.rotation / u;  // stable and upright
}

Rollout GraspTask::execute(const Eigen::VectorXd& omega, const Eigen::VectorXd& context,
                           std::uint64_t /*seed: the simulation is noise-free*/) const {
  if (context.size() != 0) throw std::invalid_argument("grasp: the task takes no context");
  GraspState state;
  return simulate(omega, &state);
}

Rollout GraspTask::simulate(const Eigen::VectorXd& omega, GraspState* state) const {
  const Eigen::VectorXd q_target = jointTargets(omega);
  ensureOde();
  const GraspOptions& o = options_;
  const double dt = o.time_step;
  GraspWorld sim;
  dWorldSetGravity(sim.world(), 0, 0, -9.81);
  dWorldSetERP(sim.world(), 0.2);
  dWorldSetCFM(sim.world(), 1e-4);  // 1e-6 occasionally ends in "LCP internal error"
  dWorldSetContactMaxCorrectingVel(sim.world(), 1.0);
  dWorldSetContactSurfaceLayer(sim.world(), 0.0005);

  std::deque<GeomTag> tags;  // stable addresses for geom user data
  auto tag = [&](dGeomID g, GeomTag::Kind kind, int finger) {
    tags.push_back(GeomTag{kind, finger});
    dGeomSetData(g, &tags.back());
  };
  tag(dCreatePlane(sim.space(), 0, 0, 1, 0), GeomTag::kTable, -1);

  // The object, resting on the table, centred under the palm.
  dBodyID object = dBodyCreate(sim.world());
  if (o.object == GraspObject::kBox) {
    dMass m;
    dMassSetBoxTotal(&m, o.box_mass, o.box_size.x(), o.box_size.y(), o.box_size.z());
    dBodySetMass(object, &m);
    dBodySetPosition(object, 0, 0, 0.5 * o.box_size.z());
    dGeomID g = dCreateBox(sim.space(), o.box_size.x(), o.box_size.y(), o.box_size.z());
    dGeomSetBody(g, object);
    tag(g, GeomTag::kObject, -1);
  } else {
    // A taper along x approximated by six capsules of growing radius on one body; the mass is
    // shared by volume and the body frame moved to the centre of mass (ODE requires it there).
    constexpr int kSegments = 6;
    const double seg = o.pestle_length / kSegments;
    std::vector<double> radius(kSegments), volume(kSegments);
    double total_volume = 0.0;
    for (int i = 0; i < kSegments; ++i) {
      radius[i] = o.pestle_thin_radius +
                  (o.pestle_thick_radius - o.pestle_thin_radius) * (i + 0.5) / kSegments;
      volume[i] = kPi * radius[i] * radius[i] * seg;
      total_volume += volume[i];
    }
    dMass total;
    dMassSetZero(&total);
    std::vector<double> cx(kSegments);
    for (int i = 0; i < kSegments; ++i) {
      cx[i] = -0.5 * o.pestle_length + (i + 0.5) * seg;
      dMass m;
      dMassSetCylinderTotal(&m, o.pestle_mass * volume[i] / total_volume, 1, radius[i], seg);
      dMatrix3 r;
      dRFromAxisAndAngle(r, 0, 1, 0, 0.5 * kPi);  // the cylinder's z axis along x
      dMassRotate(&m, r);
      dMassTranslate(&m, cx[i], 0, 0);
      dMassAdd(&total, &m);
    }
    const double com_x = total.c[0];
    dMassTranslate(&total, -total.c[0], -total.c[1], -total.c[2]);
    dBodySetMass(object, &total);
    // Resting on the thick end's radius; the small tilt of the taper settles in the first steps.
    dBodySetPosition(object, com_x, 0, o.pestle_thick_radius + 0.0005);
    for (int i = 0; i < kSegments; ++i) {
      // Rounded ends overlap the neighbours (one body: no self-collision), smoothing the steps.
      dGeomID g = dCreateCapsule(sim.space(), radius[i], seg);
      dGeomSetBody(g, object);
      dGeomSetOffsetPosition(g, cx[i] - com_x, 0, 0);
      dMatrix3 r;
      dRFromAxisAndAngle(r, 0, 1, 0, 0.5 * kPi);
      dGeomSetOffsetRotation(g, r);
      tag(g, GeomTag::kObject, -1);
    }
  }
  dReal r0[12];
  std::copy(dBodyGetRotation(object), dBodyGetRotation(object) + 12, r0);
  const double z0 = dBodyGetPosition(object)[2];

  // The palm: kinematic (infinite mass), its velocity set each step to land on the script.
  dBodyID palm = dBodyCreate(sim.world());
  dBodySetKinematic(palm);
  const double palm_z = kPalmBottom + kPalmThickness / 2;
  dBodySetPosition(palm, 0, 0, palm_z);
  {
    dGeomID g = dCreateBox(sim.space(), kPalmWidthX, kPalmWidthY, kPalmThickness);
    dGeomSetBody(g, palm);
    tag(g, GeomTag::kPalm, -1);
  }

  // Fingers hang straight down from the palm's underside; joint angle 0 = straight. The hinge
  // axis points so that a positive angle curls the finger toward the object (y = 0).
  dBodyID links[kFingers][kLinks];
  dJointID hinges[kFingers][kLinks];
  for (int f = 0; f < kFingers; ++f) {
    const double axis_x = kFingerY[f] > 0 ? -1.0 : 1.0;
    double top = kPalmBottom;
    for (int l = 0; l < kLinks; ++l) {
      dBodyID b = dBodyCreate(sim.world());
      dMass m;
      dMassSetCapsuleTotal(&m, kLinkMass[l], 3, kLinkRadius, kLinkLength[l]);
      dBodySetMass(b, &m);
      dBodySetPosition(b, kFingerX[f], kFingerY[f], top - 0.5 * kLinkLength[l]);
      dGeomID g = dCreateCapsule(sim.space(), kLinkRadius, kLinkLength[l]);
      dGeomSetBody(g, b);
      tag(g, GeomTag::kFinger, f);
      dJointID h = dJointCreateHinge(sim.world(), nullptr);
      dJointAttach(h, b, l == 0 ? palm : links[f][l - 1]);
      dJointSetHingeAnchor(h, kFingerX[f], kFingerY[f], top);
      dJointSetHingeAxis(h, axis_x, 0, 0);
      dJointSetHingeParam(h, dParamFMax, 0.0);
      links[f][l] = b;
      hinges[f][l] = h;
      top -= kLinkLength[l];
    }
  }

  const double end = duration();
  const int steps = static_cast<int>(std::lround(end / dt));
  const int window_start = static_cast<int>(std::lround((end - kWindow) / dt));

  Contacts contacts;
  contacts.sim = &sim;
  Eigen::Vector3d force_sum = Eigen::Vector3d::Zero();
  int window_steps = 0;
  constexpr int kFrames = kDisplayFrames;
  Eigen::MatrixXd joint_log(steps + 1, 9);
  Eigen::MatrixXd object_log(steps + 1, 2);
  for (int s = 0; s <= steps; ++s) {
    const double t = s * dt;
    for (int f = 0; f < kFingers; ++f) {
      for (int l = 0; l < kLinks; ++l)
        joint_log(s, f * kLinks + l) = dJointGetHingeAngle(hinges[f][l]);
    }
    object_log(s, 0) = dBodyGetPosition(object)[1];
    object_log(s, 1) = dBodyGetPosition(object)[2];
    if (s == steps) break;

    const Eigen::Vector3d next = palmPosition(t + dt);
    const dReal* now = dBodyGetPosition(palm);
    dBodySetLinearVel(palm, (next.x() - now[0]) / dt, (next.y() - now[1]) / dt,
                      (next.z() - now[2]) / dt);
    const double ramp = smoothStep(t / kRamp);
    for (int f = 0; f < kFingers; ++f) {
      const double thumb = f == 2 ? 2.0 : 1.0;
      for (int l = 0; l < kLinks; ++l) {
        const dJointID h = hinges[f][l];
        double vel = 0.0, fmax = 0.0;
        const bool failed = o.failure && o.failure->finger == f && o.failure->joint == l;
        if (failed && o.failure->mode == JointFailureMode::kStuck) {
          vel = 0.0;  // locked where it is: at the open pose
          fmax = 100.0;
        } else if (!failed || o.failure->mode == JointFailureMode::kWeak) {
          const double weak = failed ? 0.25 : 1.0;
          const double e = ramp * q_target[f * kLinks + l] - dJointGetHingeAngle(h);
          vel = std::clamp(15.0 * e, -6.0, 6.0);
          fmax = weak * std::min(thumb * o.gain_scale * o.max_torque[l],
                                 0.02 + thumb * o.gain_scale * o.kp[l] * std::abs(e));
        }
        dJointSetHingeParam(h, dParamVel, vel);
        dJointSetHingeParam(h, dParamFMax, fmax);
      }
    }
    contacts.feedback.clear();
    contacts.owner.clear();
    dSpaceCollide(sim.space(), &contacts, &nearCallback);
    dWorldStep(sim.world(), dt);
    if (s + 1 > window_start) {
      Eigen::Vector3d per_finger[kFingers];
      for (auto& v : per_finger) v.setZero();
      for (std::size_t i = 0; i < contacts.owner.size(); ++i) {
        const dJointFeedback& fb = contacts.feedback[i];
        const dReal* fv = contacts.owner[i].second ? fb.f1 : fb.f2;  // force on the finger
        per_finger[contacts.owner[i].first] += Eigen::Vector3d(fv[0], fv[1], fv[2]);
      }
      for (int f = 0; f < kFingers; ++f) force_sum[f] += per_finger[f].norm();
      ++window_steps;
    }
    dJointGroupEmpty(sim.contacts());
  }

  Rollout out;
  out.outcome = force_sum / std::max(window_steps, 1);
  state->lift = dBodyGetPosition(object)[2] - z0;
  if (o.object == GraspObject::kBox) {
    state->rotation = rotationAngleDegrees(r0, dBodyGetRotation(object));
  } else {
    // Tilt of the pestle's axis (body x) from its initial direction: a spin about its own
    // axis leaves it as upright as it was.
    const dReal* r1 = dBodyGetRotation(object);
    const Eigen::Vector3d a0(r0[0], r0[4], r0[8]), a1(r1[0], r1[4], r1[8]);
    state->rotation = std::acos(std::clamp(a0.dot(a1), -1.0, 1.0)) * 180.0 / kPi;
  }
  out.ground_truth = grade(*state);
  if (o.outcome_rotation) {
    out.outcome.conservativeResize(4);
    out.outcome[3] = state->rotation / 10.0;
  }
  out.trajectory.duration = end;
  const int frames = std::min(kFrames, steps + 1);
  out.trajectory.joint_angles.resize(frames, 9);
  out.trajectory.end_effector.resize(frames, 2);
  for (int fr = 0; fr < frames; ++fr) {
    const int s = static_cast<int>(std::lround(static_cast<double>(fr) * steps / (frames - 1)));
    out.trajectory.joint_angles.row(fr) = joint_log.row(s);
    out.trajectory.end_effector.row(fr) = object_log.row(s);
  }
  if (!out.outcome.allFinite() || !std::isfinite(state->lift)) {
    throw std::runtime_error("grasp: the simulation diverged (non-finite forces)");
  }
  return out;
}

}  // namespace arl
