#pragma once
/// @file
/// What a closed loop sees through a camera: the simulated camera (sim/camera.hpp) fed the
/// true pose every tick, its late and noisy frames fused by a PoseEstimator, and the pose the
/// law acts on under a stated hold policy; a stream that stops is reported, not extrapolated.

#include <cstdint>
#include <optional>
#include <sstream>
#include <string>

#include "deltaarray/control/pose_estimator.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/sim/camera.hpp"

namespace deltaarray {

/// A camera loop's settings: the camera, the estimator and the hold policy.
struct CameraLoopOptions {
  CameraOptions camera;
  PoseEstimatorOptions estimator;
  HoldPolicy hold = HoldPolicy::kUnset;  ///< must be stated when the camera is slower than the tick

  /// @throws invalid_argument for bad camera or estimator options, or a camera slower than
  ///   @p tickLength (s) without a stated hold policy (checkCameraLoop).
  void validate(double tickLength) const {
    camera.validate();
    estimator.validate();
    checkCameraLoop(camera, hold, tickLength);
  }
};

/// The camera loop of the robustness experiments (issue 14; tasks/fault_conditions.hpp): 30 Hz,
/// 50 ms late, 0.5 mm and 0.5 degree noise (the CameraOptions defaults), 10 % of the frames
/// dropped, a constant-velocity Kalman filter with process noise 1e-3 m^2/s^3 (bandwidth about
/// 19 rad/s, above the pose law's 10 /s) and 0.3 rad^2/s^3, predicting to the present.
inline CameraLoopOptions robustnessCameraLoop() {
  constexpr double kDropout = 0.1;
  constexpr double kAccelerationDensity = 1e-3;        // m^2/s^3
  constexpr double kAngularAccelerationDensity = 0.3;  // rad^2/s^3
  CameraLoopOptions o;
  o.camera.dropoutProbability = kDropout;
  o.estimator.accelerationDensity = kAccelerationDensity;
  o.estimator.angularAccelerationDensity = kAngularAccelerationDensity;
  o.hold = HoldPolicy::kPredict;
  return o;
}

/// One rollout's camera and estimator. Copyable (a job holds one per rollout).
class CameraLoop {
 public:
  /// A loop of @p options whose camera draws from @p seed (replacing options.camera.seed,
  /// so that each task's camera is its own).
  /// @throws invalid_argument as CameraLoopOptions::validate(@p tickLength).
  CameraLoop(const CameraLoopOptions& options, double tickLength, std::uint64_t seed)
      : options_(options), camera_(withSeed(options.camera, seed)), estimator_(options.estimator) {
    options.validate(tickLength);
    if (options_.hold == HoldPolicy::kUnset) options_.hold = HoldPolicy::kPredict;  // fast camera
  }

  /// Feeds the true pose @p truth at time @p t to the camera, fuses every frame delivered by
  /// then, and returns the pose the law acts on: nothing before the first frame arrives.
  /// Allocation-free. @throws invalid_argument for a non-finite pose or time going back.
  std::optional<Pose2> step(double t, const Pose2& truth) {
    camera_.observe(t, truth);
    camera_.deliver(t, [&](const PoseMeasurement& m) { estimator_.update(m); });
    if (!estimator_.initialized()) return std::nullopt;
    return estimator_.poseFor(t, options_.hold);
  }

  /// Why the loop cannot go on at @p t (no frame used for longer than the estimator's
  /// maxAge), or nothing.
  std::optional<std::string> lostReason(double t) const {
    if (!estimator_.lost(t)) return std::nullopt;
    std::ostringstream os;
    os << "camera stream lost: no frame for " << estimator_.age(t) << " s at t = " << t
       << " s (maxAge " << options_.estimator.maxAge << " s)";
    return os.str();
  }

  const PoseEstimator& estimator() const { return estimator_; }
  const SimulatedCamera& camera() const { return camera_; }

 private:
  static CameraOptions withSeed(CameraOptions o, std::uint64_t seed) {
    o.seed = seed;
    return o;
  }
  CameraLoopOptions options_;
  SimulatedCamera camera_;
  PoseEstimator estimator_;
};

}  // namespace deltaarray
