#pragma once
/// @file
/// One Simbody force element for the contact of every fingertip sphere with the object:
/// Hunt-Crossley normal force and regularized friction (deltaarray::ContactModel), with the
/// fingertips' positions and velocities taken analytically from the rollout protocol's
/// FingertipSource.

#include "deltaarray/simbody/detail/simbody_include.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/sim/contact_geometry.hpp"
#include "deltaarray/sim/fingertip_record.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/sim/physics_engine.hpp"
#include "deltaarray/sim/world.hpp"
#include "deltaarray/simbody/contact_law.hpp"
#include "deltaarray/simbody/part_contact.hpp"

namespace deltaarray::simbody {

namespace detail {
/// Rotation @p R and origin @p p of the Simbody transform @p X, as Eigen types.
inline void toEigen(const SimTK::Transform& X, Mat3& R, Vec3& p) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      R(i, j) = X.R()[i][j];
  p = Vec3(X.p()[0], X.p()[1], X.p()[2]);
}
}  // namespace detail

/// The force element (a Force::Custom implementation) for all fingertips.
///
/// Normal force: Hunt & Crossley, f_n = k x^{3/2} (1 + 3/2 c xdot) clamped at >= 0, in the
/// form Simbody's HuntCrossleyForce uses (ContactModel; simbody/contact_law.hpp, which the
/// part-to-part contact of simbody/part_contact.hpp shares). Friction opposes the tangential slip
/// velocity v_t with magnitude mu(s) f_n, s = |v_t| / v_tr:
///   mu(s) = mu_s s (2 - s)                              for s < 1,
///   mu(s) = mu_d + (mu_s - mu_d) / (1 + (s - 1)^2)      for s >= 1.
/// Below the transition velocity the force rises linearly from zero slip (so that the ODE
/// stays smooth) to mu_s at s = 1 with zero slope; above it, a Stribeck-like fall to mu_d
/// (the excess halves at s = 2 and decays as 1/s^2, as in Simbody's HuntCrossleyForce,
/// f = f_n min(s, 1) (mu_d + 2 (mu_s - mu_d) / (1 + s^2)), whose peak is also mu_s at
/// s = 1; ours is C1 there). With mu_s = mu_d (the default) it is regularized Coulomb
/// friction, mu_d f_n s (2 - s) below v_tr and mu_d f_n above.
///
/// Not thread safe across states (it keeps a fingertip workspace): one per simulator.
class FingertipContactForce : public SimTK::Force::Custom::Implementation {
 public:
  /// @param object the free body of the object; its body frame is at the shape's geometric
  ///   centre (the centre of mass lies at spec.comOffset in it), where the geometry is.
  /// @param spec object shape (validated).
  /// @param fingertipRadius sphere radius, m (> 0).
  /// @param params contact model (validated).
  /// @param source fingertip positions and velocities; must outlive this force. With a
  ///   revision (FingertipSource::revision()), the force reuses the contact summary of a
  ///   state whose time and object pose and velocity it has just evaluated (Simbody realizes
  ///   the same state several times per step).
  /// @throws invalid_argument for invalid spec, radius or params.
  FingertipContactForce(const SimTK::MobilizedBody& object, const ObjectSpec& spec,
                        double fingertipRadius, const ContactModel& params,
                        const FingertipSource& source)
      : object_(object), spec_(spec), radius_(fingertipRadius), params_(params), source_(source) {
    spec.validate();
    params.validate();
    checkPositive(fingertipRadius, "FingertipContactForce", "fingertipRadius (m)");
    P_.resize(source.fingertipCount(), 3);
    V_.resize(source.fingertipCount(), 3);
    // Broad phase about the body origin, the geometric centre the geometry is centred on.
    boundRadius_ = spec.boundingSphereRadius() + fingertipRadius;
  }

  /// Adds the net contact force and torque to the object's entry of @p bodyForces.
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& /*particleForces*/,
                 SimTK::Vector& /*mobilityForces*/) const override {
    const ContactSummary s = summarize(state);
    // Simbody applies body forces at the body origin (torque about it), expressed in Ground.
    SimTK::SpatialVec& f = bodyForces[object_.getMobilizedBodyIndex()];
    f[0] += SimTK::Vec3(s.torque.x(), s.torque.y(), s.torque.z());
    f[1] += SimTK::Vec3(s.force.x(), s.force.y(), s.force.z());
  }

  /// Elastic energy stored in the contacts, J.
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    return summarize(state).potentialEnergy;
  }

  /// Evaluates every fingertip's contact at @p state (realized to Velocity stage). With
  /// @p frame, also fills it with every fingertip's position and contact (allocates).
  ContactSummary summarize(const SimTK::State& state, FingertipFrame* frame = nullptr) const {
    const SimTK::SpatialVec& vel = object_.getBodyVelocity(state);
    const SimTK::Transform& X = object_.getBodyTransform(state);
    // Everything the summary depends on: the source's revision, time, pose and velocity.
    const std::optional<std::uint64_t> revision = source_.revision();
    MemoKey key;
    key.t = state.getTime();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        key.x[3 * i + j] = X.R()[i][j];
    for (int i = 0; i < 3; ++i) {
      key.x[9 + i] = X.p()[i];
      key.x[12 + i] = vel[0][i];
      key.x[15 + i] = vel[1][i];
    }
    if (!frame && revision && memoValid_ && *revision == memoRevision_ && key == memoKey_)
      return memo_;
    ContactSummary out = evaluate(key, X, frame);
    memoValid_ = revision.has_value();
    if (memoValid_) {
      memoRevision_ = *revision;
      memoKey_ = key;
      memo_ = out;
    }
    return out;
  }

  /// The contact model.
  const ContactModel& params() const { return params_; }
  /// Fingertip sphere radius, m.
  double fingertipRadius() const { return radius_; }

 private:
  /// Time, rotation (row-major), origin, angular and linear velocity of the object: the state
  /// a summary depends on (with the source's revision). Compared bit for bit: the same bits
  /// in give the same summary out, NaN included.
  struct MemoKey {
    double t = 0.0;
    double x[18] = {};
    bool operator==(const MemoKey& o) const {
      return std::memcmp(&t, &o.t, sizeof(double)) == 0 && std::memcmp(x, o.x, sizeof(x)) == 0;
    }
  };

  ContactSummary evaluate(const MemoKey& key, const SimTK::Transform& X,
                          FingertipFrame* frame) const {
    source_.fingertips(key.t, P_, V_);
    Mat3 R;
    Vec3 p;
    detail::toEigen(X, R, p);
    const Vec3 w(key.x[12], key.x[13], key.x[14]);
    const Vec3 v(key.x[15], key.x[16], key.x[17]);
    ContactSummary out;
    if (!P_.allFinite() || !V_.allFinite()) {
      // A broken fingertip source must not vanish into a clamp: poison the force so that the
      // state turns non-finite and the rollout reports divergence.
      const double nan = std::numeric_limits<double>::quiet_NaN();
      out.force.setConstant(nan);
      out.torque.setConstant(nan);
      out.normalForce = out.maxPenetration = out.potentialEnergy = nan;
      return out;
    }
    if (frame) {
      *frame = FingertipFrame::zero(static_cast<int>(P_.rows()), key.t);
      frame->positions = P_;
    }
    const Eigen::Index n = P_.rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      const Vec3 tip = P_.row(i).transpose();
      const Vec3 rel = tip - p;
      if (rel.squaredNorm() >= boundRadius_ * boundRadius_) continue;  // broad phase
      const SphereContact sc = sphereObjectContact(spec_, R.transpose() * rel, radius_);
      if (!sc.touching) continue;
      const Vec3 nrm = R * sc.normal;                  // from object towards fingertip
      const Vec3 arm = R * sc.point;                   // contact point from the body origin
      const Vec3 vObj = v + w.cross(arm);              // object material point velocity
      const Vec3 vRel = vObj - V_.row(i).transpose();  // object relative to fingertip
      const double xdot = vRel.dot(nrm);               // > 0: penetration growing
      const double x = sc.depth;
      const double fe = hertzForce(params_, x);
      const double fn = huntCrossleyForce(params_, fe, xdot);  // finite inputs here
      Vec3 f = -fn * nrm;                                      // fingertip pushes the object away
      addFriction(params_, fn, vRel - xdot * nrm, f);
      if (frame) {
        frame->forces.row(i) = f.transpose();
        frame->normals.row(i) = nrm.transpose();
        frame->points.row(i) = (p + arm).transpose();
        frame->depths[i] = x;
      }
      out.force += f;
      out.torque += arm.cross(f);
      ++out.contacts;
      out.normalForce += fn;
      out.maxPenetration = std::max(out.maxPenetration, x);
      out.potentialEnergy += 0.4 * fe * x;
    }
    return out;
  }

  SimTK::MobilizedBody object_;
  ObjectSpec spec_;
  double radius_;
  ContactModel params_;
  const FingertipSource& source_;
  double boundRadius_ = 0.0;
  mutable PointMatrix P_, V_;
  // The last summary computed, for a source with a revision (summarize()).
  mutable bool memoValid_ = false;
  mutable std::uint64_t memoRevision_ = 0;
  mutable MemoKey memoKey_;
  mutable ContactSummary memo_;
};

/// The contact of several parts with one another (issue 28) as a Simbody force element: at
/// every evaluation it reads every part's pose and velocity, evaluates PartContacts (libccd's
/// MPR on their convex pieces, the Hunt-Crossley law with friction) and applies each part's
/// net force and torque about its body origin. Allocation-free per evaluation.
class PartContactForce : public SimTK::Force::Custom::Implementation {
 public:
  /// @param bodies the parts' free bodies, in the order of @p contacts' parts (one each).
  /// @param contacts the parts' contact model.
  /// @throws invalid_argument unless there is one body per part.
  PartContactForce(std::vector<SimTK::MobilizedBody> bodies, PartContacts contacts)
      : bodies_(std::move(bodies)), contacts_(std::move(contacts)) {
    DELTAARRAY_CHECK(static_cast<int>(bodies_.size()) == contacts_.partCount(),
                     "PartContactForce: expected one body per part ("
                         << contacts_.partCount() << "), got " << bodies_.size());
    poses_.resize(bodies_.size());
    velocities_.resize(bodies_.size());
    result_ = contacts_.makeResult();
  }

  /// Adds every part's net part-to-part force and torque to its entry of @p bodyForces.
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& /*particleForces*/,
                 SimTK::Vector& /*mobilityForces*/) const override {
    const PartContactResult& r = evaluate(state);
    for (std::size_t k = 0; k < bodies_.size(); ++k) {
      // Simbody applies body forces at the body origin (torque about it), expressed in Ground.
      SimTK::SpatialVec& f = bodyForces[bodies_[k].getMobilizedBodyIndex()];
      f[0] += SimTK::Vec3(r.torques[k].x(), r.torques[k].y(), r.torques[k].z());
      f[1] += SimTK::Vec3(r.forces[k].x(), r.forces[k].y(), r.forces[k].z());
    }
  }

  /// Elastic energy stored in the part-to-part contacts, J.
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    return evaluate(state).potentialEnergy;
  }

  /// The contacts at @p state (realized to Velocity stage); valid until the next call.
  const PartContactResult& evaluate(const SimTK::State& state) const {
    for (std::size_t k = 0; k < bodies_.size(); ++k) {
      detail::toEigen(bodies_[k].getBodyTransform(state), poses_[k].world_R_body, poses_[k].origin);
      const SimTK::SpatialVec& v = bodies_[k].getBodyVelocity(state);
      velocities_[k].angular = Vec3(v[0][0], v[0][1], v[0][2]);
      velocities_[k].linear = Vec3(v[1][0], v[1][1], v[1][2]);
    }
    contacts_.evaluate(poses_, velocities_, result_);
    return result_;
  }

  /// The parts' contact model.
  const PartContacts& contacts() const { return contacts_; }

 private:
  std::vector<SimTK::MobilizedBody> bodies_;
  PartContacts contacts_;
  mutable std::vector<PartPose> poses_;
  mutable std::vector<PartVelocity> velocities_;
  mutable PartContactResult result_;
};

}  // namespace deltaarray::simbody
