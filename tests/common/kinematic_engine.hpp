#pragma once
// A kinematic physics engine for the tests (sim/physics_engine.hpp): no dynamics, no contact
// forces resolved. The object rests on the highest fingertips under its footprint and moves
// with them: its horizontal velocity is the mean of the supporting fingertips' (those within
// Options::supportTolerance of the highest top), its yaw rate their mean rigid rotation about
// their centroid, both kept at 1 - Options::slip of that; without a fingertip under it, it
// falls freely under gravity until it lands. Each supporting fingertip carries an equal share
// of m g straight up (so the normal force of an object at rest is m g exactly) at a nominal
// overlap of Options::contactDepth.
//
// It runs the whole rollout protocol (deltaarray::ArraySimulator) fast and without Simbody:
// fingertip composition (faults, base offsets), recording, statuses, stop rules, callbacks.
// It does not tilt, bounce or collide sideways. It is the one engine the tests of tasks/ and
// mpi/ run on (with carrier_controller.hpp's controller, whose fingertip velocities say how
// the object moves), and it passes the conformance suite's cases that need no dynamics
// (tests/sim/test_engine_conformance.cpp).
//
// What a test may set (Options): a slip ratio (the object keeps a known fraction of the
// support's motion), and a top fingertip speed beyond which reset() refuses the motion as
// "cannot be resolved", as an engine with a step cap does (simbody::Engine). What a test may
// read: resets() and start(), the rollouts the protocol started and where.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include <Eigen/Geometry>

#include <deltaarray/core/error.hpp>
#include <deltaarray/core/types.hpp>
#include <deltaarray/sim/physics_engine.hpp>
#include <deltaarray/sim/world.hpp>

namespace deltaarray::test {

class KinematicEngine {
 public:
  struct Options {
    double timestep = 0.005;         ///< fixed internal step, s
    double supportTolerance = 1e-4;  ///< fingertip tops this close to the highest carry, m
    double contactDepth = 1e-6;      ///< nominal overlap of a supporting fingertip, m
    /// Fraction of the support's motion the object loses, in [0, 1]: it moves at (1 - slip)
    /// times the supporting fingertips' velocity and yaw rate (0: it rides them exactly).
    double slip = 0.0;
    /// reset() refuses a fingertip motion faster than this (FingertipMotion::peakSpeed), m/s;
    /// infinity: none.
    double maxFingertipSpeed = std::numeric_limits<double>::infinity();
    void validate() const {
      constexpr const char* kWhere = "KinematicEngine::Options";
      checkPositive(timestep, kWhere, "timestep (s)");
      checkNonNegative(supportTolerance, kWhere, "supportTolerance (m)");
      checkPositive(contactDepth, kWhere, "contactDepth (m)");
      checkInRange(slip, 0.0, 1.0, kWhere, "slip");
      DELTAARRAY_CHECK(maxFingertipSpeed > 0.0, kWhere << ": maxFingertipSpeed (m/s) must be > 0 "
                                                          "(infinity: no limit), got "
                                                       << maxFingertipSpeed);
    }
  };
  static constexpr const char* kName = "kinematic";

  KinematicEngine(const World& world, int fingertips, const FingertipSource& source,
                  const Options& options)
      : world_(world), source_(source), options_(options) {
    world.validate(fingertips);
    options.validate();
    P_.resize(fingertips, 3);
    V_.resize(fingertips, 3);
  }

  void reset(const BodyState& start, const FingertipMotion& motion) {
    DELTAARRAY_CHECK(motion.peakSpeed <= options_.maxFingertipSpeed,
                     "KinematicEngine::reset: the fingertip motion cannot be resolved: a peak "
                     "fingertip speed of "
                         << motion.peakSpeed << " m/s exceeds Options::maxFingertipSpeed "
                         << options_.maxFingertipSpeed << " m/s");
    ++resets_;
    start_ = start;
    t_ = 0.0;
    steps_ = 0;
    lastStep_ = 0.0;
    position_ = start.position;
    yaw_ = 2.0 * std::atan2(start.orientation.z(), start.orientation.w());
    velocity_ = start.linearVelocity;
    yawRate_ = 0.0;
    falling_ = true;
    settle();
  }

  StepStatus step(double tEnd) {
    // The fingertips changed since the last settle (the controller, in onTick): move with
    // them from now on, not with the support of before (as a dynamic engine's next force
    // evaluation would).
    const std::optional<std::uint64_t> revision = source_.revision();
    if (!revision || revision != settledRevision_) settle();
    const double h = tEnd - t_ <= options_.timestep ? tEnd - t_ : options_.timestep;
    const double t1 = tEnd - t_ <= options_.timestep ? tEnd : t_ + options_.timestep;
    if (falling_) {
      position_ += h * velocity_;
      position_.z() -= 0.5 * world_.gravity * h * h;
      velocity_.z() -= world_.gravity * h;
    } else {
      position_.head<2>() += h * velocity_.head<2>();
      yaw_ += h * yawRate_;
    }
    t_ = t1;
    lastStep_ = h;
    ++steps_;
    settle();
    StepStatus status;
    if (!position_.allFinite() || !velocity_.allFinite() || !std::isfinite(yaw_)) {
      status.ok = false;
      status.message = "non-finite state";
    }
    return status;
  }

  double time() const { return t_; }
  long steps() const { return steps_; }
  double lastStepSize() const { return lastStep_; }
  /// Rollouts started (reset() calls that were accepted) since construction.
  long resets() const { return resets_; }
  /// The start state of the last rollout, as the protocol placed it.
  const BodyState& start() const { return start_; }

  BodyState body() const {
    BodyState b;
    b.position = position_;
    b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_, Vec3::UnitZ()));
    b.linearVelocity = velocity_;
    b.angularVelocity = Vec3(0.0, 0.0, falling_ ? 0.0 : yawRate_);
    b.linearAcceleration = Vec3(0.0, 0.0, falling_ ? -world_.gravity : 0.0);
    return b;
  }

  ContactSummary contacts(FingertipFrame* frame = nullptr) const {
    source_.fingertips(t_, P_, V_);
    const int n = static_cast<int>(P_.rows());
    if (frame) {
      *frame = FingertipFrame::zero(n, t_);
      frame->positions = P_;
    }
    ContactSummary out;
    if (falling_) return out;
    const double share = world_.object.mass * world_.gravity / supporting_;
    for (int i = 0; i < n; ++i) {
      if (!supports(i)) continue;
      ++out.contacts;
      out.normalForce += share;
      out.force.z() += share;
      // Under the fingertip, a radius less the overlap above its centre (the normal is -z).
      const Vec3 point =
          P_.row(i).transpose() + (world_.fingertipRadius - options_.contactDepth) * Vec3::UnitZ();
      out.torque += (point - position_).cross(Vec3(0.0, 0.0, share));
      out.maxPenetration = options_.contactDepth;
      if (frame) {
        frame->forces.row(i) << 0.0, 0.0, share;
        frame->normals.row(i) << 0.0, 0.0, -1.0;  // from the object towards the fingertip
        frame->points.row(i) = point.transpose();
        frame->depths[i] = options_.contactDepth;
      }
    }
    return out;
  }

  void fingertipsChanged() { settle(); }

 private:
  // Sphere top under the footprint at fingertip i's position, m; -infinity when it is not
  // under it (as ArraySimulator::restingBottomZ()).
  double topOf(int i) const {
    const ObjectSpec& spec = world_.object;
    const double r = world_.fingertipRadius;
    const double c = std::cos(yaw_), s = std::sin(yaw_);
    const Vec2 d = P_.row(i).head<2>().transpose() - position_.head<2>();
    const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    double horiz = 0.0;
    if (spec.shape == ObjectShape::kPolygon) {
      horiz = std::max(0.0, -spec.footprintSignedDistanceLocal(local));  // 0 inside
    } else if (spec.shape == ObjectShape::kCuboid) {
      horiz = Vec2(std::max(0.0, std::abs(local.x()) - 0.5 * spec.sizeX),
                   std::max(0.0, std::abs(local.y()) - 0.5 * spec.sizeY))
                  .norm();
    } else {
      horiz = std::max(0.0, local.norm() - spec.radius());
    }
    if (!(horiz < r)) return -std::numeric_limits<double>::infinity();
    return P_(i, 2) + std::sqrt(r * r - horiz * horiz);
  }
  bool supports(int i) const { return tops_[i] >= top_ - options_.supportTolerance; }

  // The support at t_: lands a falling object that reached it, lifts a resting one onto it,
  // and takes the supporting fingertips' motion; lets it fall when nothing is under it.
  void settle() {
    settledRevision_ = source_.revision();
    source_.fingertips(t_, P_, V_);
    const int n = static_cast<int>(P_.rows());
    tops_.resize(n);
    top_ = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      tops_[i] = topOf(i);
      top_ = std::max(top_, tops_[i]);
    }
    const double half = 0.5 * world_.object.thickness;
    const double bottom = position_.z() - half;
    if (!std::isfinite(top_) || (falling_ && bottom > top_) ||
        (!falling_ && bottom > top_ + options_.supportTolerance)) {
      falling_ = true;  // nothing under it, still in flight, or the support dropped away
      supporting_ = 0;
      return;
    }
    falling_ = false;
    position_.z() = top_ + half;
    Vec2 mean = Vec2::Zero();
    Vec2 centroid = Vec2::Zero();
    supporting_ = 0;
    for (int i = 0; i < n; ++i) {
      if (!supports(i)) continue;
      mean += V_.row(i).head<2>().transpose();
      centroid += P_.row(i).head<2>().transpose();
      ++supporting_;
    }
    mean /= supporting_;
    centroid /= supporting_;
    double num = 0.0, den = 0.0;  // least-squares rigid rotation rate about the centroid
    for (int i = 0; i < n; ++i) {
      if (!supports(i)) continue;
      const Vec2 r = P_.row(i).head<2>().transpose() - centroid;
      const Vec2 v = V_.row(i).head<2>().transpose() - mean;
      num += r.x() * v.y() - r.y() * v.x();
      den += r.squaredNorm();
    }
    const double keep = 1.0 - options_.slip;
    yawRate_ = den > 0.0 ? keep * (num / den) : 0.0;
    // The object's centre moves as the rigid motion of the support carries it (less the slip).
    const Vec2 arm = position_.head<2>() - centroid;
    velocity_.head<2>() = keep * mean + yawRate_ * Vec2(-arm.y(), arm.x());
    velocity_.z() = 0.0;
  }

  World world_;
  const FingertipSource& source_;
  Options options_;
  mutable PointMatrix P_, V_;
  Eigen::VectorXd tops_;
  double top_ = 0.0;
  int supporting_ = 0;
  double t_ = 0.0;
  long steps_ = 0;
  double lastStep_ = 0.0;
  Vec3 position_ = Vec3::Zero();
  double yaw_ = 0.0;
  Vec3 velocity_ = Vec3::Zero();
  double yawRate_ = 0.0;
  bool falling_ = true;
  std::optional<std::uint64_t> settledRevision_;  // the source's revision at the last settle()
  long resets_ = 0;
  BodyState start_;
};

static_assert(checkPhysicsEngine<KinematicEngine>());

}  // namespace deltaarray::test
