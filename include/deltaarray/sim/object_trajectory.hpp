#pragma once
/// @file
/// The recorded motion of the carried object: one sample per control tick.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/core/text_file.hpp"
#include "deltaarray/core/types.hpp"

namespace deltaarray {

/// State of the object at one instant (world frame, SI units).
struct ObjectSample {
  double t = 0.0;  ///< time, s
  /// The geometric centre of the shape (the body-frame origin, ObjectSpec), m: what a camera
  /// sees and what tasks, metrics and controllers steer; the centre of mass only when
  /// ObjectSpec::comOffset is zero (it lies at position + orientation * comOffset).
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< world_R_object
  Vec3 linearVelocity = Vec3::Zero();      ///< of the geometric centre, m/s
  Vec3 angularVelocity = Vec3::Zero();     ///< world frame, rad/s
  Vec3 linearAcceleration = Vec3::Zero();  ///< of the geometric centre, instantaneous, m/s^2
  int contacts = 0;                        ///< fingertips touching the object
  double normalForce = 0.0;                ///< sum of the contact normal-force magnitudes, N

  /// Every member, once (core/fields.hpp): what mpi::Serializer writes.
  static constexpr auto fields() {
    return std::make_tuple(field("t", &ObjectSample::t), field("position", &ObjectSample::position),
                           field("orientation", &ObjectSample::orientation),
                           field("linearVelocity", &ObjectSample::linearVelocity),
                           field("angularVelocity", &ObjectSample::angularVelocity),
                           field("linearAcceleration", &ObjectSample::linearAcceleration),
                           field("contacts", &ObjectSample::contacts),
                           field("normalForce", &ObjectSample::normalForce));
  }

  /// The heading: the angle of the body x axis projected on the world x-y plane, rad in
  /// (-pi, pi] (the yaw of the Z-Y-X angles).
  double heading() const {
    const Mat3 R = orientation.toRotationMatrix();
    return std::atan2(R(1, 0), R(0, 0));
  }

  /// The tilt of the body z axis from the world's vertical, rad in [0, pi] (tiltAngle of the
  /// orientation).
  double tilt() const {
    return std::acos(std::clamp(orientation.toRotationMatrix()(2, 2), -1.0, 1.0));
  }

  /// True when every number of the sample is finite.
  bool allFinite() const {
    return std::isfinite(t) && position.allFinite() && orientation.coeffs().allFinite() &&
           linearVelocity.allFinite() && angularVelocity.allFinite() &&
           linearAcceleration.allFinite() && std::isfinite(normalForce);
  }
};
static_assert(listsEveryField<ObjectSample>(),
              "ObjectSample::fields() must list every member (core/fields.hpp)");

/// Samples of the object's state in time order; what a rollout records at every tick.
class ObjectTrajectory {
 public:
  using Samples = std::vector<ObjectSample>;

  /// Reserves room for @p n samples (avoids reallocation during a rollout).
  void reserve(std::size_t n) { samples_.reserve(n); }

  /// Appends @p s. @throws invalid_argument if s is not finite or is not later than the last.
  void push_back(const ObjectSample& s) {
    DELTAARRAY_CHECK(s.allFinite(), "ObjectTrajectory::push_back: sample at t = "
                                        << s.t << " has a non-finite value");
    DELTAARRAY_CHECK(samples_.empty() || s.t > samples_.back().t,
                     "ObjectTrajectory::push_back: times must increase, got " << s.t << " after "
                                                                              << samples_.back().t);
    samples_.push_back(s);
  }

  /// Removes every sample.
  void clear() { samples_.clear(); }
  /// Number of samples.
  std::size_t size() const { return samples_.size(); }
  /// True without samples.
  bool empty() const { return samples_.empty(); }
  /// Sample @p i (0 <= i < size(); checked in debug builds only).
  const ObjectSample& operator[](std::size_t i) const {
    DELTAARRAY_ASSERT(i < samples_.size());
    return samples_[i];
  }
  /// First and last sample (the trajectory must not be empty).
  const ObjectSample& front() const { return samples_.front(); }
  const ObjectSample& back() const { return samples_.back(); }
  Samples::const_iterator begin() const { return samples_.begin(); }
  Samples::const_iterator end() const { return samples_.end(); }

  /// Writes a CSV table with a header line: t, x, y, z, qw, qx, qy, qz, vx, vy, vz, wx, wy,
  /// wz, ax, ay, az, contacts, normal_force (SI units).
  void writeCsv(std::ostream& os) const {
    os << "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,contacts,normal_force\n";
    const auto prec = os.precision(10);
    for (const ObjectSample& s : samples_) {
      const Eigen::Quaterniond& q = s.orientation;
      os << s.t << ',' << s.position.x() << ',' << s.position.y() << ',' << s.position.z() << ','
         << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z() << ',' << s.linearVelocity.x()
         << ',' << s.linearVelocity.y() << ',' << s.linearVelocity.z() << ','
         << s.angularVelocity.x() << ',' << s.angularVelocity.y() << ',' << s.angularVelocity.z()
         << ',' << s.linearAcceleration.x() << ',' << s.linearAcceleration.y() << ','
         << s.linearAcceleration.z() << ',' << s.contacts << ',' << s.normalForce << '\n';
    }
    os.precision(prec);
  }

  /// writeCsv() into the file @p path, all or nothing (writeFileAtomically(), core/text_file.hpp).
  /// @throws io_error "ObjectTrajectory::saveCsv: cannot write PATH: reason" if it cannot be
  ///   written; @p path is then as it was.
  void saveCsv(const std::string& path) const {
    deltaarray::writeFileAtomically(
        path, [this](std::ostream& os) { writeCsv(os); }, "ObjectTrajectory::saveCsv");
  }

  /// True when both record exactly the same numbers (bitwise reproducibility checks).
  friend bool operator==(const ObjectTrajectory& a, const ObjectTrajectory& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const ObjectSample &x = a.samples_[i], &y = b.samples_[i];
      if (x.t != y.t || x.position != y.position ||
          x.orientation.coeffs() != y.orientation.coeffs() ||
          x.linearVelocity != y.linearVelocity || x.angularVelocity != y.angularVelocity ||
          x.linearAcceleration != y.linearAcceleration || x.contacts != y.contacts ||
          x.normalForce != y.normalForce)
        return false;
    }
    return true;
  }
  friend bool operator!=(const ObjectTrajectory& a, const ObjectTrajectory& b) { return !(a == b); }

 private:
  Samples samples_;
};

}  // namespace deltaarray
