#pragma once
/// @file
/// Closing the loop on the measured object pose (position and heading): the twist extension
/// of PositionFeedback (control/feedback.hpp), an extension of the paper, whose policies are
/// open loop and translate only.

#include <algorithm>
#include <cmath>

#include "deltaarray/control/footprint_activation.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// When a PoseFeedback holds a reached goal (holding()), with hysteresis and two bands.
/// - The tight band: the hold starts once both errors of the measured pose are within
///   (position, heading) and ends once either exceeds (releasePosition, releaseHeading).
/// - The fallback band, for goals the law does not keep in the tight band: the hold starts
///   once both errors are within (fallbackPosition, fallbackHeading), either `patience`
///   measurements after the error first entered that band without reaching the tight one, or
///   at once after the error, some hold having started, left the fallback band again (the
///   gait rocks the part at this goal); it ends beyond the fallback's release tolerances.
/// - No hold ends during its first `settle` measurements (the gait is still fading out).
/// - With `average` > 1 a settled hold is judged on the mean of the errors measured since the
///   settle (the release tolerances against the mean's), and not before `average` of them: no
///   hold then ends during its first settle + average measurements.
/// While it holds, an ArrayController stops the gait and stands the fingertips level
/// (ArrayController::hold); see PoseFeedback::holding().
///
/// On by default. A demanding user expects a part that has reached its goal to stay put: with
/// the gait running at the goal the two phase groups keep taking turns to lift the part, and
/// where one row of fingertips carries it the part rocks about that row every cycle (measured
/// 8.5-14 deg of tilt and 1.1-1.6 mm of centre swing on 3 of 15 simulated pose tasks, issue 25).
/// Why two bands: a hold freezes the error it starts at, and a held part creeps (on z-defects
/// it rests tilted on three fingertips and slides at the regularized friction's speed for the
/// tilt's share of its weight, 0.13 mm/s, docs/physics.md, "A held plate's creep"), so the
/// hold starts late and ends early where the law converges (its error reaches 0.01 mm at most
/// goals); one band of 0.25 mm with a 1 mm release (the first design) froze 0.14 mm on average
/// and let the creep reach 1 mm on translate's seeds 1-10 (docs/results.md, "The hold").
/// Turn it off (`enabled = false`) to keep the gait running, e.g. to compare with the law alone.
struct PoseHoldOptions {
  bool enabled = true;
  /// The hold starts when |goal - p| <= position, m (> 0). 0.05 mm: the law's error at the
  /// goal falls to 0.01 mm on most of translate's seeds without a hold, so it gets there
  /// within a few ticks, and the error it freezes is small.
  double position = 0.00005;
  /// The hold starts when the heading error is <= heading, rad (> 0): 0.1 deg.
  double heading = 0.1 * kPi / 180.0;
  /// A hold started in the tight band ends when |goal - p| > releasePosition, m
  /// (>= position): 0.05 mm, the band itself (once settled), so that the creep of a part held
  /// on z-defects (0.13 mm/s) hands it back to the law within a second instead of sliding on
  /// (0.1 mm: final error 0.0042 spacings on z-defects against 0.0031; docs/results.md).
  double releasePosition = 0.00005;
  /// A hold started in the tight band ends when the heading error is > releaseHeading, rad
  /// (>= heading): 0.5 deg.
  double releaseHeading = 0.5 * kPi / 180.0;
  /// Measurements (ticks, in the library's rollouts; >= 0) at the start of a hold at which it
  /// is not released: 10 ticks, the controller's blend (ControllerOptions::holdBlendTime,
  /// 0.5 s) at the rollouts' 0.05 s ticks. Until the gait has faded out, a part that rocks
  /// still swings, and a tight release would hand it straight back to the rocking gait.
  int settle = 10;
  /// Measurements (ticks, in the library's rollouts; >= 0) after the error first entered the
  /// fallback band without reaching the tight one, after which the hold starts in the
  /// fallback band. 20 ticks: two cycles of the paper's gait. The count starts again with the
  /// goal (PoseFeedback::setGoal) and after each hold started in the tight band; it runs on
  /// while the error leaves the fallback band (a rocking part swings out and back).
  int patience = 20;
  /// The fallback band: the hold starts, after `patience`, when |goal - p| <=
  /// fallbackPosition, m (>= position): 0.25 mm, the first design's band.
  double fallbackPosition = 0.00025;
  /// ... and the heading error is <= fallbackHeading, rad (>= heading): 0.25 deg.
  double fallbackHeading = 0.25 * kPi / 180.0;
  /// A hold started in the fallback band ends when |goal - p| > fallbackReleasePosition, m
  /// (>= fallbackPosition): 0.25 mm, the band itself: the settle measurements keep the swing
  /// of a part that stands level from ending the hold, and a part that creeps out is held
  /// again as soon as the gait brings it back (a 1 mm release let the creep on z-defects reach
  /// 1 mm; measured on translate's seeds 1-10, docs/results.md, "The hold").
  double fallbackReleasePosition = 0.00025;
  /// ... or the heading error is > fallbackReleaseHeading, rad (>= fallbackHeading): 1 deg.
  double fallbackReleaseHeading = 1.0 * kPi / 180.0;
  /// Measurements (>= 1) whose mean a settled hold is judged on: 1 judges each measurement
  /// alone (a sensor without noise). A held part stands still once the gait has faded (the
  /// settle), so the mean of n noisy measurements of it errs sqrt(n) times less than one: a
  /// camera loop's estimate of a part at rest errs 0.83 mm and 0.56 deg rms
  /// (robustnessCameraLoop, measured in examples/shapes.cpp), beyond the start bands above and
  /// about the release ones, and a hold judged on single estimates starts and ends on the
  /// noise. From the end of the settle
  /// on the errors are averaged (a running mean over the first `average` measurements, then
  /// an exponential mean of that length, so that a creep is still seen), and no judgement is
  /// made before `average` of them (see noisyPoseHold()).
  int average = 1;
};

/// The hold for a pose seen through a noisy camera (CameraLoop): one band, started on a single
/// estimate and judged, once settled, on the mean of 20 (PoseHoldOptions::average; 1 s at the
/// rollouts' 0.05 s ticks). Made for robustnessCameraLoop(), whose estimate of a part at rest
/// errs 0.83 mm and 0.56 deg rms (measured, examples/shapes.cpp): the mean of 20 errs about
/// 0.19 mm and 0.13 deg (as independent draws; the estimates are correlated over about a tick).
/// - Start: 0.5 mm and 0.3 deg on one estimate, which a part at the goal meets on about one
///   tick in eight (the noise alone), so a hold starts soon after the part arrives.
/// - Release: 0.5 mm and 0.4 deg on the mean, inside the tasks' 0.05 spacings and 1 deg by
///   about four of the mean's standard deviations in heading, so a hold that ends was off the
///   goal, and one that lasts is within 0.4 deg (and creeps out of it within a second).
/// A hold started on a lucky estimate of a part off the goal is released after the settle and
/// the average (1.5 s) and the law carries the part on: the decisions of PoseHoldOptions'
/// defaults (0.05 mm, 0.1 deg, judged on each measurement) are below this camera's noise.
/// The fallback band is the tight one, so the two kinds of hold decide alike (and
/// holdingByFallback() says only which rule started a hold).
inline PoseHoldOptions noisyPoseHold() {
  constexpr double kDeg = kPi / 180.0;
  PoseHoldOptions h;
  h.position = h.releasePosition = 0.0005;
  h.heading = 0.3 * kDeg;
  h.releaseHeading = 0.4 * kDeg;
  h.fallbackPosition = h.fallbackReleasePosition = h.position;  // the fallback band: the same
  h.fallbackHeading = h.heading;
  h.fallbackReleaseHeading = h.releaseHeading;
  h.average = 20;
  return h;
}

/// Settings of a PoseFeedback besides its goal and its speed budget.
struct PoseFeedbackOptions {
  /// k_p, 1/s (> 0): v = k_p (goal - p) before the cap. 3 / s at a gait period of 1 s
  /// converges in a few cycles without overshoot (as PositionFeedback's gain).
  double positionGain = 3.0;
  /// k_theta, 1/s (> 0): omega = k_theta e_theta before the cap.
  double headingGain = 3.0;
  /// Fraction of maxSpeed reserved for turning, in (0, 1): the speed cap is
  /// (1 - share) maxSpeed, the angular-speed cap share maxSpeed / footprintRadius.
  double rotationShare = 0.5;
  /// n >= 1: the footprint looks the same after a turn of 2 pi / n (a rectangle 2, a square
  /// 4, an equilateral triangle 3), so the heading goal is the nearest of goal.yaw + 2 pi k / n;
  /// 0: continuous symmetry (a disk), every heading meets the goal (heading error 0). The
  /// object's own: ObjectSpec::symmetryOrder().
  int symmetry = 1;
  /// Holding a reached goal (see PoseHoldOptions; on by default).
  PoseHoldOptions hold;
};

/// Proportional pose feedback as a VelocityField: a rigid twist about the measured object
/// centre c that drives the measured pose (x, y, yaw) to a goal pose.
///
/// For a measured pose (p, theta) and an optional feed-forward twist (v_ff, omega_ff):
/// @code
/// e_theta = wrapAngle(goal.yaw - theta, 2 pi / n)              // in (-pi / n, pi / n]; n = 0: 0
/// v       = v_ff + k_p (goal.position - p),   |v| capped at maxLinearSpeed()
/// omega   = omega_ff + k_theta e_theta,       |omega| capped at maxAngularSpeed()
/// V_i     = v + omega x r_i,   r_i = p_i - c, shortened to length R beyond R
/// @endcode
/// where p_i is delta i's centre and R the footprint's circumradius about its centre (every
/// point of the object lies within R of c). The caps are maxLinearSpeed = (1 - s) maxSpeed
/// and maxAngularSpeed = s maxSpeed / R for the rotation share s, so every delta under the
/// object is asked for |V_i| <= |v| + |omega| R <= maxSpeed (Twist2::maxSpeedWithin), and by
/// the shortening beyond R so is every other delta: the whole array stays within the budget.
///
/// Why the budget keeps strokes inside the workspace: the ArrayController turns |V_i| into
/// the stroke min(|V_i| / omega_gait, d1, reach along V_i), omega_gait = 2 pi / period. With
/// maxSpeed <= omega_gait min(d1, reach) no stroke saturates, so every fingertip under the
/// object moves at exactly the velocity of the one rigid motion asked for and none is clamped
/// by its workspace; the fingertips in contact agree instead of slipping against each other.
/// (For the default Ellipse, d1 = 0.01 m and period 0.5 s: maxSpeed <= 0.126 m/s; a cell
/// prism's reach, about half a spacing less the margin, bounds it too.) A larger budget is still
/// safe — the controller keeps every stroke inside the workspace — but the outer deltas then
/// saturate and the motion they ask for is no longer rigid.
///
/// It is the field of an ordinary `ArrayController<Grid, Partition, Trajectory,
/// PoseFeedback>` that measure()s the object once per tick (as PositionFeedback):
/// @code
/// ArrayController controller(grid, TwoPhase{}, Ellipse{},
///                            PoseFeedback(Pose2(0.1, 0.1, 0.5), 0.05, 0.071, {3.0, 3.0, 0.5, 4}));
/// request.onTick = [&](int, const ObjectSample& s) {
///   controller.field().measure(Pose2(s.position.head<2>(), s.heading()));
/// };
/// @endcode
/// Before the first measurement the command is zero (the fingertips lift in place).
///
/// Holding a reached goal (options.hold, on by default): measure() also decides whether the
/// goal is reached (holding(), with hysteresis: PoseHoldOptions). The law decides, because only
/// it knows the goal and its error; the ArrayController carries it out, because only it knows
/// the gait and the fingertips' heights: its observeObject(), called every tick before the law
/// measures (as runTranslation and the examples do), reads holding() and blends every carrying
/// fingertip from its gait to a level stand (no stroke, the height of the gait's top) over
/// ControllerOptions::holdBlendTime, and back into the gait when the hold ends. The command
/// itself is not changed by the hold (the controller fades the whole gait, stroke and lift,
/// along one smoothstep, so the setpoints stay continuous). PathTracker, whose reference moves,
/// does not hold.
class PoseFeedback {
 public:
  /// @param goal the pose the object should reach (world x, y, m, within +-kMaxPositionM;
  ///   yaw, rad; finite).
  /// @param maxSpeed the largest speed asked of any delta, m/s (> 0).
  /// @param footprintRadius R: the largest distance of a point of the object's footprint from
  ///   its centre, m (> 0; a square of side a: a / sqrt(2)).
  /// @param options gains, rotation share and symmetry (see PoseFeedbackOptions).
  /// @throws invalid_argument for a goal outside the position range (core/ranges.hpp), a
  ///   non-positive maxSpeed, footprintRadius or gain, a rotation share outside (0, 1), a
  ///   negative symmetry, or hold tolerances that are not > 0, whose release tolerances are below
  ///   them, whose fallback band is inside the tight one, a negative settle or patience, or an
  ///   average below 1.
  PoseFeedback(const Pose2& goal, double maxSpeed, double footprintRadius,
               const PoseFeedbackOptions& options = {}) {
    checkPositive(maxSpeed, "PoseFeedback", "maxSpeed (m/s)");
    checkPositive(footprintRadius, "PoseFeedback", "footprintRadius (m)");
    checkPositive(options.positionGain, "PoseFeedback", "options.positionGain (1/s)");
    checkPositive(options.headingGain, "PoseFeedback", "options.headingGain (1/s)");
    DELTAARRAY_CHECK(
        std::isfinite(options.rotationShare) && options.rotationShare > 0.0 &&
            options.rotationShare < 1.0,
        "PoseFeedback: options.rotationShare must be in (0, 1), got " << options.rotationShare);
    DELTAARRAY_CHECK(options.symmetry >= 0,
                     "PoseFeedback: options.symmetry must be >= 0 (turns of 2 pi / n that leave "
                     "the footprint unchanged; 0: every turn), got "
                         << options.symmetry);
    checkHold(options.hold);
    setGoal(goal);
    maxSpeed_ = maxSpeed;
    radius_ = footprintRadius;
    options_ = options;
    maxLinear_ = (1.0 - options.rotationShare) * maxSpeed;
    maxAngular_ = options.rotationShare * maxSpeed / footprintRadius;
  }

  /// VelocityField: v + omega x r for the current command, r = @p world_p - c shortened to
  /// length footprintRadius() beyond it (c: the last measured centre), m/s.
  Vec2 velocity(int /*index*/, const Vec2& world_p) const {
    Vec2 r = world_p - center_;
    const double n2 = r.squaredNorm();
    if (n2 > radius_ * radius_) r *= radius_ / std::sqrt(n2);
    return command_.velocityAt(r);
  }

  /// Closes the loop: the command becomes commandFor(@p pose, @p feedForward) and its centre
  /// the measured one; with the hold enabled, holding() is updated (PoseHoldOptions: it starts
  /// in the tight band, or in the fallback band after the patience or once the part has left
  /// it again, and ends beyond the band's release tolerances once settled, judged on the mean
  /// of `average` measurements when that is > 1). Call it once a tick: the settle, patience and
  /// average counts are in measurements. Allocation-free.
  /// @throws invalid_argument for a pose outside the position range (core/ranges.hpp) or a
  ///   non-finite feed-forward (command and hold kept).
  void measure(const Pose2& pose, const Twist2& feedForward = Twist2()) {
    command_ = commandFor(pose, feedForward);
    center_ = pose.position();
    if (!options_.hold.enabled) return;
    const double position = (goal_.position() - pose.position()).norm();
    const double heading = std::abs(headingError(pose.yaw));
    const PoseHoldOptions& h = options_.hold;
    if (holding_) {
      // The first measurements of a hold are not judged: the controller blends the gait out
      // over them, and a rocking part still swings (up to 1.8 mm) until it stands level.
      if (heldFor_ < h.settle) {
        ++heldFor_;
        return;
      }
      double judgedPosition = position, judgedHeading = heading;
      if (h.average > 1) {  // the still part's mean error (PoseHoldOptions::average)
        const Vec3 error(goal_.x - pose.x, goal_.y - pose.y, headingError(pose.yaw));
        if (averaged_ < h.average) ++averaged_;
        meanError_ += (error - meanError_) / double(averaged_);
        if (averaged_ < h.average) return;
        judgedPosition = meanError_.head<2>().norm();
        judgedHeading = std::abs(meanError_.z());
      }
      holding_ = fallbackHold_
                     ? judgedPosition <= h.fallbackReleasePosition &&
                           judgedHeading <= h.fallbackReleaseHeading
                     : judgedPosition <= h.releasePosition && judgedHeading <= h.releaseHeading;
      return;
    }
    const bool inFallback = position <= h.fallbackPosition && heading <= h.fallbackHeading;
    // Once a hold has started, a part the gait carries out of the fallback band again does
    // not stay at this goal under the gait (it rocks): from then on it is held in the
    // fallback band.
    unsteady_ = unsteady_ || (reached_ && !inFallback);
    if (!unsteady_ && position <= h.position && heading <= h.heading) {
      startHold(false);
      waiting_ = false;  // the law converges: the fallback waits afresh after this hold
      waited_ = 0;
      return;
    }
    waiting_ = waiting_ || inFallback;
    if (waiting_ && waited_ <= h.patience) ++waited_;
    if (inFallback && (unsteady_ || waited_ > h.patience)) startHold(true);
  }

  /// Whether the goal counts as reached and held (options.hold; false when the hold is
  /// disabled, before the first measurement and after setGoal()): an ArrayController with this
  /// law stops the gait while it is true (see the class documentation).
  bool holding() const { return holding_; }
  /// Whether the current hold started in the fallback band (PoseHoldOptions::patience);
  /// false while not holding.
  bool holdingByFallback() const { return holding_ && fallbackHold_; }

  /// The twist (about the measured centre) the law gives for a measured @p pose and a
  /// feed-forward twist (the reference's velocity, PathTracker), capped; the field is not
  /// changed.
  /// @throws invalid_argument for a pose outside the position range (x, y within
  ///   +-kMaxPositionM, core/ranges.hpp) or a non-finite feed-forward (a lost track must not
  ///   become a NaN velocity on the hardware; a pose at 1e308 m would, through goal - p).
  Twist2 commandFor(const Pose2& pose, const Twist2& feedForward = Twist2()) const {
    checkPose(pose, "PoseFeedback::commandFor", "measured pose");
    DELTAARRAY_CHECK(
        feedForward.isFinite(),
        "PoseFeedback::commandFor: feed-forward twist must be finite, got " << feedForward);
    Twist2 out(feedForward.v + options_.positionGain * (goal_.position() - pose.position()),
               feedForward.omega + options_.headingGain * headingError(pose.yaw));
    const double speed = out.v.norm();
    if (speed > maxLinear_) out.v *= maxLinear_ / speed;
    out.omega = std::clamp(out.omega, -maxAngular_, maxAngular_);
    return out;
  }

  /// The heading error to the nearest equivalent goal heading, rad in (-pi / n, pi / n]:
  /// symmetricHeadingError(goal.yaw - @p yaw, n) (0 for continuous symmetry, n = 0). Not
  /// validated (NaN in, NaN out).
  double headingError(double yaw) const {
    return symmetricHeadingError(goal_.yaw - yaw, options_.symmetry);
  }

  /// Replaces the goal (a path's reference each tick, PathTracker); the hold ends until the
  /// new goal is reached (PoseHoldOptions: the patience and the rocking rule start afresh).
  /// @throws invalid_argument for a goal outside the position range (core/ranges.hpp; the
  ///   goal and the hold are kept).
  void setGoal(const Pose2& goal) {
    checkPose(goal, "PoseFeedback", "goal");
    goal_ = Pose2(goal.x, goal.y, wrapAngle(goal.yaw));
    holding_ = false;
    fallbackHold_ = false;
    reached_ = false;
    unsteady_ = false;
    waiting_ = false;
    waited_ = 0;
  }

  /// The current command: a twist about center(), m/s and rad/s.
  const Twist2& command() const { return command_; }
  /// The last measured centre (the twist's reference point), m; the origin before any.
  const Vec2& center() const { return center_; }
  /// The goal (heading wrapped to (-pi, pi]).
  const Pose2& goal() const { return goal_; }
  double maxSpeed() const { return maxSpeed_; }
  double footprintRadius() const { return radius_; }
  /// Cap of |v|: (1 - rotationShare) maxSpeed, m/s.
  double maxLinearSpeed() const { return maxLinear_; }
  /// Cap of |omega|: rotationShare maxSpeed / footprintRadius, rad/s.
  double maxAngularSpeed() const { return maxAngular_; }
  const PoseFeedbackOptions& options() const { return options_; }

 private:
  Pose2 goal_;
  double maxSpeed_ = 1.0;
  double radius_ = 1.0;
  PoseFeedbackOptions options_;
  double maxLinear_ = 0.5;
  double maxAngular_ = 0.5;
  Twist2 command_;
  Vec2 center_ = Vec2::Zero();
  bool holding_ = false;
  bool fallbackHold_ = false;      // the hold started in the fallback band
  bool waiting_ = false;           // the error has entered the fallback band: patience counts
  int waited_ = 0;                 // measurements counted, up to patience + 1
  int heldFor_ = 0;                // measurements of the current hold, up to settle
  bool reached_ = false;           // a hold has started since the goal was set
  bool unsteady_ = false;          // since then the error has left the fallback band
  int averaged_ = 0;               // measurements in meanError_, up to hold.average
  Vec3 meanError_ = Vec3::Zero();  // the settled hold's mean (goal - p, heading error)

  void startHold(bool fallback) {
    holding_ = true;
    heldFor_ = 0;
    averaged_ = 0;
    meanError_.setZero();
    fallbackHold_ = fallback;
    reached_ = true;
  }

  static void checkHold(const PoseHoldOptions& h) {
    checkPositive(h.position, "PoseFeedback", "options.hold.position (m)");
    checkPositive(h.heading, "PoseFeedback", "options.hold.heading (rad)");
    // Each bound is finite and at least the one it must contain.
    auto atLeast = [](double value, double bound, const char* name, const char* boundName) {
      DELTAARRAY_CHECK(std::isfinite(value) && value >= bound,
                       "PoseFeedback: options.hold."
                           << name << " must be finite and >= options.hold." << boundName << " ("
                           << bound << "), got " << value);
    };
    atLeast(h.releasePosition, h.position, "releasePosition", "position");
    atLeast(h.releaseHeading, h.heading, "releaseHeading", "heading");
    atLeast(h.fallbackPosition, h.position, "fallbackPosition", "position");
    atLeast(h.fallbackHeading, h.heading, "fallbackHeading", "heading");
    atLeast(h.fallbackReleasePosition, h.fallbackPosition, "fallbackReleasePosition",
            "fallbackPosition");
    atLeast(h.fallbackReleaseHeading, h.fallbackHeading, "fallbackReleaseHeading",
            "fallbackHeading");
    DELTAARRAY_CHECK(
        h.settle >= 0,
        "PoseFeedback: options.hold.settle (measurements) must be >= 0, got " << h.settle);
    DELTAARRAY_CHECK(
        h.average >= 1,
        "PoseFeedback: options.hold.average (measurements) must be >= 1, got " << h.average);
    DELTAARRAY_CHECK(
        h.patience >= 0,
        "PoseFeedback: options.hold.patience (measurements) must be >= 0, got " << h.patience);
  }
};

static_assert(is_velocity_field_v<PoseFeedback>,
              "deltaarray: PoseFeedback must be a VelocityField");

/// Pose control as it ran best in simulation: the law's options, its speed budget and the
/// footprint activation it runs with.
struct PoseControlSettings {
  PoseFeedbackOptions law;
  double maxSpeed = 0.05;  ///< PoseFeedback's maxSpeed, m/s
  FootprintActivationOptions activation;
};

/// The settings chosen by a sweep on the simulated 8x8 arrays (docs/results.md, "Pose
/// control"): position and heading gains 10 /s, rotation share 0.5, speed budget 0.08 m/s
/// (below 2 pi d1 / period of the paper's ellipses, 0.10-0.13 m/s: no stroke saturates), and
/// activation margin -10 mm (at margin 0 a phase group can hold the object on one row of
/// deltas only, and it rocks about that row, measured at 7 of 9 rocking goals), for an object
/// of @p symmetry-fold symmetry. A reached goal is held (PoseHoldOptions' defaults): even at
/// margin -10 mm the gait running at the goal rocks the plate on some goals (issue 25).
inline PoseControlSettings simulatedPoseControl(int symmetry = 1) {
  PoseControlSettings s;
  s.law = PoseFeedbackOptions{10.0, 10.0, 0.5, symmetry, PoseHoldOptions{}};
  s.maxSpeed = 0.08;
  s.activation.margin = -0.010;
  return s;
}

/// Pose control through a noisy camera (a CameraLoop of robustnessCameraLoop()'s noise:
/// 0.5 mm and 0.5 deg a frame): simulatedPoseControl(@p symmetry) with position and heading
/// gains 5 / s and the averaged hold (noisyPoseHold()). Why both (measured in
/// examples/shapes.cpp, the ten benchmark shapes with z-defects, Simbody, docs/results.md
/// "Parts of any shape"):
/// - The hold: judged on single estimates, a part at rest is held and released on the noise
///   (the estimate errs 0.83 mm and 0.56 deg rms, its bands are 0.05-0.25 mm and 0.1-1 deg),
///   and 28 of the 34 misses were a part left 1-3 deg off its heading.
/// - The gains: the law turns the estimate's noise into commands (10 / s x 0.56 deg is a
///   5.6 deg/s jitter of the asked turn rate), and between holds the gait carries the part
///   1-3 deg and 1-1.5 mm about the goal; lower gains stir it less, at the price of a slower
///   approach (time to goal 3.7 -> 4.0 s for the block).
/// - 5 / s: of 4, 5 and 6 / s (seed 1, z-defects, Simbody: the shapes meeting success >= 19
///   of 20 and mean errors <= 0.02 spacings and 0.5 deg, the parallelogram's stalls apart):
///   4 / s: 8 of 9 (a semicircle task stalled 13 deg off); 5 / s: 9; 6 / s: 8 (the cross 17 of
///   20). Chosen on the tasks it is reported on; MuJoCo's run and another seed check it
///   (docs/results.md).
inline PoseControlSettings cameraPoseControl(int symmetry = 1) {
  constexpr double kGain = 5.0;  // 1/s
  PoseControlSettings s = simulatedPoseControl(symmetry);
  s.law.positionGain = s.law.headingGain = kGain;
  s.law.hold = noisyPoseHold();
  return s;
}

}  // namespace deltaarray
