#pragma once
/// @file
/// Which deltas behave unlike their commands, from the object's response alone (issue 14:
/// unknown faults are detectable): a per-delta anomaly score from a quasi-static friction
/// model of the commanded fingertip motion and the measured object motion. What feeds it and
/// what measures it have headers of their own (control/anomaly_score.hpp includes them all):
/// the load shares (load_shares.hpp), the recorder of what the controller commanded each
/// delta in contact (contact_command_recorder.hpp), the closed loop (anomaly_monitor.hpp) and
/// the top-k hit counts (top_k_hits.hpp).
///
/// The model (an extension of the paper, whose deltas are all healthy). While the object is
/// carried, each delta i in contact pushes it along its slip, the commanded fingertip velocity
/// u_i relative to the object's velocity at the contact point c_i, v(c_i) = v + omega x r_i,
/// r_i = c_i - p, with a force proportional to its contact weight a_i, its share n_i of the
/// object's weight, and an unknown effectiveness e_i (healthy 1; dead, never touching, 0).
/// Friction in its linear range (the slips of a carried object stay below the simulator's
/// transition velocity, 1 cm/s, most of the time) and quasi-static equilibrium of the planar
/// force and of the torque about p make the object's twist z = (v, omega L) the weighted
/// rigid fit of the commands:
/// @code
/// G(e) z = h(e),  G = sum_i w_i [I, J r_i / L; (J r_i / L)^T, |r_i|^2 / L^2],
///                 h = sum_i w_i [u_i; r_i x u_i / L],  w_i = e_i a_i n_i,  J r = (-r_y, r_x)
/// @endcode
/// (L: a length that puts the rotation in velocity units). Each observation compares the
/// measured twist z with the prediction zh of an all-healthy array (e = 1). To first order in
/// d = e - 1 (Sec. "Observability" below for why this form):
/// @code
/// y = G(1) (z - zh) = sum_i d_i c_i + k_v q_v + k_w q_w,
/// c_i = a_i n_i [s_i; r_i x s_i / L],  s_i = u_i - zh(c_i)    (the slip the command asks of i)
/// q_v = -G(1) (zh_v, 0),  q_w = -G(1) (0, zh_w)      (an optional free drag: the object lags)
/// @endcode
/// a linear regression whose regressors c_i come from the commands alone and whose response y
/// carries the measurement noise. Over the observations, with B = sum C^T C, b = sum C^T y and
/// a ridge towards "healthy" scaled by each delta's own commanded motion
/// m_i = sum a_i n_i |u_i|^2:
/// @code
/// (B + lambda diag(m, 0, 0)) (d, k) = b,   e = 1 + d,   score_i = (1 - e_i) / sd_i
/// @endcode
/// so lambda is dimensionless: delta i's data outweigh its prior once its excitation
/// B_ii / m_i exceeds about lambda. The score is the effect in standard errors,
/// sd_i^2 = sigma^2 (K^-1)_ii with K the matrix above and sigma^2 the residual per degree of
/// freedom (3 per observation with a contact, less the observed deltas and the drag): a delta
/// seen briefly or barely excited cannot rank high on a noisy e_i alone.
/// The load shares n_i are those of a rigid object on equally stiff contacts at one height
/// (planar deflection): n_i = max(0, alpha + beta . r_i) with sum a_i n_i = sum a_i and
/// sum a_i n_i r_i = 0 about the reference point (the centre of mass); the contacts the
/// object pivots off carry nothing (loadShares(): the equilibrium on contacts that only push).
///
/// The gauge. A fit's residuals balance (sum_i c_i = 0 in every observation), so the data fix
/// e only up to a common factor over each set of deltas that share observations (in a
/// two-phase gait, each phase group under the object): the object's motion depends on how
/// the contacts share the work, not on its total. The ridge sets that factor, so the faulty
/// deltas pull their set's healthy ones above 1 (to 1.1-1.5 with 3 dead of 13 in the tests);
/// putting each set's median at 1 instead ranked no better in simulation (docs/results.md).
///
/// Observability. When the command is a rigid twist (a uniform translation, PoseFeedback's
/// twist, unsaturated), every s_i is zero: B = 0, every e_i stays at 1 and every score at 0
/// whatever the object does. The live deltas alone reproduce the motion and a dead one leaves
/// no trace. Only commands that differ from the rigid fit (a probe, field/probe.hpp;
/// saturation; the blend at the footprint's edge) carry information; excitation() reports how
/// much each delta got. Why regressors from the commands and not from the measured motion:
/// the equivalent homogeneous form sum_i e_i a_i n_i (u_i - v(c_i)) = 0 puts the measurement
/// noise into every column; its least-squares fit is then pulled towards e = 0 for every
/// delta at once (noise penalizes the common scale of e: healthy deltas at 0.3-0.6 in
/// simulation), and it ranked worse through the camera (docs/results.md, "Detecting unknown
/// faults").

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include "deltaarray/control/load_shares.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/grid/grid_traits.hpp"

namespace deltaarray {

/// Settings of a DeltaAnomalyScore.
struct AnomalyScoreOptions {
  /// lambda: the ridge towards e_i = 1, relative to each delta's commanded motion (finite,
  /// > 0; dimensionless, see the file comment).
  double ridge = 0.1;
  /// L: the length that turns the rotation into velocity units, m (finite, >= 0; 0: the grid's
  /// spacing).
  double lengthScale = 0.0;
  /// Fit the free drag (k_v, k_w) (two unknowns beside e), which takes up a lag common to every
  /// delta (the object slower than its command) that the e_i would otherwise have to explain.
  /// Off by default: in simulation the plate follows its contacts, and through the camera the
  /// ranking was better without it (docs/results.md, "Detecting unknown faults").
  bool drag = false;
  /// Weigh each contact by its load share n_i (planar deflection about the reference point);
  /// false: n_i = 1.
  bool loadSharing = true;
  /// A delta counts as excited once excitation() >= this (finite, >= 0).
  double minExcitation = 1e-3;

  /// @throws invalid_argument naming @p where for a value outside the ranges above.
  void validate(const char* where) const {
    checkPositive(ridge, where, "options.ridge");
    checkNonNegative(lengthScale, where, "options.lengthScale (m)");
    checkNonNegative(minExcitation, where, "options.minExcitation");
  }
};

/// The per-delta anomaly score of the file comment, for the deltas of @p Grid.
///
/// Use: observe() once per observation (a control tick, or a stance window: the motion of
/// the object and each delta's commanded contact velocity over it, e.g. from a
/// ContactCommandRecorder, or let an AnomalyMonitor do it); then scores() (the anomaly in
/// standard errors, what ranking() sorts by), effectiveness() (e), effect() (|1 - e|).
/// e is relative within each set of co-observed deltas (the gauge, file comment): with
/// several faults in a set its healthy deltas sit above 1.
/// observe() never allocates, nor does the solve behind the results (everything is sized at
/// construction).
/// @tparam Grid a GridTopology (its kSize and its delta centres).
template <typename Grid>
class DeltaAnomalyScore {
  static_assert(is_grid_topology_v<Grid>,
                "deltaarray: DeltaAnomalyScore needs a GridTopology (see "
                "deltaarray/grid/grid_traits.hpp)");

 public:
  static constexpr int kSize = Grid::kSize;
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 2>;

  /// The physical range observe() accepts, far beyond any delta array's and far inside what
  /// the sums of squares it accumulates can hold: past it (1e200 m/s, say) they overflow and
  /// the effectiveness came out NaN, so such input is rejected instead (issue 25).
  /// Commanded and object speeds, m/s.
  static constexpr double kMaxSpeed = 1e3;
  /// The object's turn rate, rad/s.
  static constexpr double kMaxTurnRate = 1e4;
  /// A contact's distance from the reference point, and the length scale L, m.
  static constexpr double kMaxDistance = 1e3;
  /// The smallest length scale L, m (rotation regressors scale with 1 / L).
  static constexpr double kMinLengthScale = 1e-6;

  /// For the deltas of @p grid. Allocates (once).
  /// @throws invalid_argument for invalid @p options, or a length scale L (options' or the
  ///   grid's spacing) outside [kMinLengthScale, kMaxDistance].
  explicit DeltaAnomalyScore(const Grid& grid, const AnomalyScoreOptions& options = {})
      : options_(options) {
    options.validate("DeltaAnomalyScore");
    length_ = options.lengthScale > 0.0 ? options.lengthScale : grid.spacing();
    DELTAARRAY_CHECK(length_ >= kMinLengthScale && length_ <= kMaxDistance,
                     "DeltaAnomalyScore: length scale L must be in ["
                         << kMinLengthScale << ", " << kMaxDistance << "] m, got " << length_);
    unknowns_ = kSize + (options.drag ? 2 : 0);
    centers_.resize(kSize, 2);
    for (int i = 0; i < kSize; ++i)
      centers_.row(i) = grid.center(i).transpose();
    B_.resize(unknowns_, unknowns_);
    b_.resize(unknowns_);
    K_.resize(unknowns_, unknowns_);
    x_.resize(unknowns_);
    work_.resize(unknowns_);
    unit_.resize(unknowns_);
    cols_.resize(3, unknowns_);
    motion_.resize(kSize);
    contact_.resize(kSize);
    share_.resize(kSize);
    e_.resize(kSize);
    effect_.resize(kSize);
    z_.resize(kSize);
    active_.resize(static_cast<std::size_t>(unknowns_));
    // Sized (and its state set, so a copy reads no uninitialised member) once, here.
    ldlt_.compute(Eigen::MatrixXd::Identity(unknowns_, unknowns_));
    reset();
  }

  /// Forgets every observation.
  void reset() {
    B_.setZero();
    b_.setZero();
    yy_ = 0.0;
    motion_.setZero();
    contact_.setZero();
    cols_.setZero();
    observations_ = 0;
    fitted_ = 0;
    dirty_ = true;
  }

  /// One observation: over it the object's reference point @p center (world, m; its centre
  /// of mass) moved at @p object.v and the object turned at @p object.omega (m/s, rad/s), and
  /// delta i's fingertip was commanded row i of @p commanded (kSize x 2, world, m/s) while it
  /// touched the object at row i of @p points (kSize x 2, world, m), for the fraction
  /// @p weights(i) of the observation (kSize entries, in [0, 1]; 0: not in contact, the row is
  /// not used). An observation without contacts changes nothing but observations(): it
  /// brings no equation, so it adds no degree of freedom to the scores' residual.
  /// Allocation-free.
  /// @throws invalid_argument for wrong shapes, non-finite values, a weight outside [0, 1],
  ///   or a value outside the physical range (kMaxSpeed, kMaxTurnRate, kMaxDistance).
  template <typename Points, typename Commanded, typename Weights>
  void observe(const Vec2& center, const Twist2& object, const Eigen::MatrixBase<Points>& points,
               const Eigen::MatrixBase<Commanded>& commanded,
               const Eigen::MatrixBase<Weights>& weights) {
    constexpr const char* kWhere = "DeltaAnomalyScore::observe";
    checkAllFinite(center, kWhere, "center (m)");
    DELTAARRAY_CHECK(object.isFinite(), kWhere << ": object motion must be finite, got " << object);
    DELTAARRAY_CHECK(object.v.norm() <= kMaxSpeed && std::abs(object.omega) <= kMaxTurnRate,
                     kWhere << ": object motion must be within " << kMaxSpeed << " m/s and "
                            << kMaxTurnRate << " rad/s, got " << object);
    checkShape(points, kSize, 2, kWhere, "points");
    checkShape(commanded, kSize, 2, kWhere, "commanded");
    DELTAARRAY_CHECK(weights.size() == kSize, kWhere << ": weights must have " << kSize
                                                     << " entries, got " << weights.size());
    // Validate everything before changing anything.
    for (int i = 0; i < kSize; ++i) {
      const double a = weights(i);
      DELTAARRAY_CHECK(std::isfinite(a) && a >= 0.0 && a <= 1.0,
                       kWhere << ": weight of delta " << i << " must be in [0, 1], got " << a);
      if (a == 0.0) continue;
      DELTAARRAY_CHECK(std::isfinite(points(i, 0)) && std::isfinite(points(i, 1)),
                       kWhere << ": point of delta " << i << " must be finite, got ("
                              << points(i, 0) << ", " << points(i, 1) << ") m");
      DELTAARRAY_CHECK(std::isfinite(commanded(i, 0)) && std::isfinite(commanded(i, 1)),
                       kWhere << ": commanded motion of delta " << i << " must be finite, got ("
                              << commanded(i, 0) << ", " << commanded(i, 1) << ") m/s");
      DELTAARRAY_CHECK(std::hypot(commanded(i, 0), commanded(i, 1)) <= kMaxSpeed,
                       kWhere << ": commanded speed of delta " << i << " must be <= " << kMaxSpeed
                              << " m/s, got (" << commanded(i, 0) << ", " << commanded(i, 1)
                              << ") m/s");
      DELTAARRAY_CHECK(
          std::hypot(points(i, 0) - center.x(), points(i, 1) - center.y()) <= kMaxDistance,
          kWhere << ": point of delta " << i << " must be within " << kMaxDistance
                 << " m of the center, got (" << points(i, 0) << ", " << points(i, 1) << ") m");
    }
    ++observations_;
    int n = 0;
    for (int i = 0; i < kSize; ++i)
      if (weights(i) > 0.0) active_[static_cast<std::size_t>(n++)] = i;
    if (n == 0) return;
    ++fitted_;
    if (options_.loadSharing) {
      loadShares(center, points, weights, share_);
    } else {
      for (int i = 0; i < kSize; ++i)
        share_(i) = weights(i) > 0.0 ? 1.0 : 0.0;
    }
    // The all-healthy prediction zh = G^-1 h (a pseudo-inverse where the contacts do not fix
    // the rotation, e.g. a single contact).
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    const double L = length_;
    for (int p = 0; p < n; ++p) {
      const int i = active_[static_cast<std::size_t>(p)];
      const double w = weights(i) * share_(i);
      const Vec2 r(points(i, 0) - center.x(), points(i, 1) - center.y());
      const Vec2 u(commanded(i, 0), commanded(i, 1));
      const Eigen::Vector3d jx(1.0, 0.0, -r.y() / L), jy(0.0, 1.0, r.x() / L);
      G += w * (jx * jx.transpose() + jy * jy.transpose());
      h += w * (u.x() * jx + u.y() * jy);
      motion_(i) += w * u.squaredNorm();
      contact_(i) += weights(i);
    }
    const Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix3d> cod(G);
    const Eigen::Vector3d zh = cod.solve(h);
    const Eigen::Vector3d zm(object.v.x(), object.v.y(), object.omega * L);
    const Eigen::Vector3d y = G * zm - h;
    for (int p = 0; p < n; ++p) {
      const int i = active_[static_cast<std::size_t>(p)];
      const double w = weights(i) * share_(i);
      const Vec2 r(points(i, 0) - center.x(), points(i, 1) - center.y());
      const Vec2 s(commanded(i, 0) - zh(0) + zh(2) * r.y() / L,
                   commanded(i, 1) - zh(1) - zh(2) * r.x() / L);
      cols_(0, i) = w * s.x();
      cols_(1, i) = w * s.y();
      cols_(2, i) = w * (r.x() * s.y() - r.y() * s.x()) / L;
    }
    if (options_.drag) {
      cols_.col(kSize) = -G * Eigen::Vector3d(zh(0), zh(1), 0.0);
      cols_.col(kSize + 1) = -G * Eigen::Vector3d(0.0, 0.0, zh(2));
      active_[static_cast<std::size_t>(n++)] = kSize;
      active_[static_cast<std::size_t>(n++)] = kSize + 1;
    }
    // B += C^T C and b += C^T y over the columns in use (the others are zero).
    for (int p = 0; p < n; ++p) {
      const int j = active_[static_cast<std::size_t>(p)];
      b_(j) += cols_.col(j).dot(y);
      for (int q = 0; q <= p; ++q) {
        const int k = active_[static_cast<std::size_t>(q)];
        const double v = cols_.col(j).dot(cols_.col(k));
        B_(j, k) += v;
        if (j != k) B_(k, j) += v;
      }
    }
    yy_ += y.squaredNorm();
    dirty_ = true;
  }

  /// As observe() with every delta acting at its centre.
  template <typename Commanded, typename Weights>
  void observe(const Vec2& center, const Twist2& object,
               const Eigen::MatrixBase<Commanded>& commanded,
               const Eigen::MatrixBase<Weights>& weights) {
    observe(center, object, centers_, commanded, weights);
  }

  /// Observations so far.
  long observations() const { return observations_; }
  /// Whether delta @p i was in contact with some commanded motion (m_i > 0): unobserved
  /// deltas keep e_i = 1, score 0, and are left out of ranking().
  /// @throws invalid_argument for a bad index.
  bool observed(int i) const {
    checkIndex(i, kSize, "DeltaAnomalyScore::observed", "delta index");
    return motion_(i) > 0.0;
  }
  /// Number of observed deltas.
  int observedCount() const { return static_cast<int>((motion_.array() > 0.0).count()); }
  /// Sum of delta @p i's contact weights a_i over the observations (observations in contact).
  /// @throws invalid_argument for a bad index.
  double contact(int i) const {
    checkIndex(i, kSize, "DeltaAnomalyScore::contact", "delta index");
    return contact_(i);
  }
  /// m_i = sum a_i n_i |u_i|^2, delta @p i's commanded motion (the ridge's scale), m^2/s^2.
  /// @throws invalid_argument for a bad index.
  double commandedMotion(int i) const {
    checkIndex(i, kSize, "DeltaAnomalyScore::commandedMotion", "delta index");
    return motion_(i);
  }
  /// B_ii / m_i: the share of delta @p i's commanded motion that differs from the rigid fit
  /// of all the commands (0 under a rigid command; 0 for an unobserved delta).
  /// @throws invalid_argument for a bad index.
  double excitation(int i) const {
    checkIndex(i, kSize, "DeltaAnomalyScore::excitation", "delta index");
    return motion_(i) > 0.0 ? B_(i, i) / motion_(i) : 0.0;
  }
  /// Whether delta @p i is observed and excitation(i) >= options().minExcitation: whether its
  /// score can say anything. @throws invalid_argument for a bad index.
  bool excited(int i) const { return observed(i) && excitation(i) >= options_.minExcitation; }

  /// e (kSize): each delta's estimated effectiveness (1 for an unobserved delta).
  const Eigen::VectorXd& effectiveness() const {
    solve();
    return e_;
  }
  /// |1 - e_i| per delta (kSize; 0 for an unobserved delta): the size of the anomaly.
  const Eigen::VectorXd& effect() const {
    solve();
    return effect_;
  }
  /// The anomaly score z_i = (1 - e_i) / sd_i per delta (kSize; 0 for an unobserved delta):
  /// how many standard errors delta i's effectiveness lies below 1, with sd_i^2 =
  /// sigma^2 (K^-1)_ii, K = B + lambda diag(m, 0, 0), and sigma^2 the residual per degree of
  /// freedom. A briefly observed or barely excited delta has a wide sd and a small score, so
  /// it does not rank high on a noisy e alone (measured: docs/results.md, "Detecting unknown
  /// faults").
  const Eigen::VectorXd& scores() const {
    solve();
    return z_;
  }
  /// The fitted drag (k_v, k_w) (the object's lag behind the all-healthy prediction, a share:
  /// 0.1 = 10 % slower); zero without options().drag.
  Vec2 drag() const {
    solve();
    return options_.drag ? Vec2(x_(kSize), x_(kSize + 1)) : Vec2::Zero();
  }
  /// The observed deltas by decreasing score, the most anomalous first (ties by index).
  /// Allocates.
  std::vector<int> ranking() const {
    solve();
    std::vector<int> out;
    for (int i = 0; i < kSize; ++i)
      if (motion_(i) > 0.0) out.push_back(i);
    std::stable_sort(out.begin(), out.end(), [&](int a, int b) { return z_(a) > z_(b); });
    return out;
  }
  /// The accumulated regressor matrix B ((kSize + 2) square with the drag, kSize without).
  const Eigen::MatrixXd& normalMatrix() const { return B_; }
  /// The accumulated C^T y (as normalMatrix()).
  const Eigen::VectorXd& normalVector() const { return b_; }
  const AnomalyScoreOptions& options() const { return options_; }
  /// L, m.
  double lengthScale() const { return length_; }

 private:
  void solve() const {
    if (!dirty_) return;
    const double lambda = options_.ridge;
    K_ = B_;
    x_ = b_;
    double trace = 0.0;
    for (int i = 0; i < unknowns_; ++i)
      trace += B_(i, i);
    for (int i = 0; i < kSize; ++i) {
      if (motion_(i) > 0.0) {
        K_(i, i) += lambda * motion_(i);
        trace += lambda * motion_(i);
      } else {  // unobserved: d_i = 0 exactly
        K_.row(i).setZero();
        K_.col(i).setZero();
        K_(i, i) = 1.0;
        x_(i) = 0.0;
      }
    }
    // The drag is free; a floor far below everything else keeps K positive definite when the
    // object was never commanded to move (its columns are zero then).
    const double floor = 1e-12 * (trace / unknowns_ + 1e-300);
    for (int i = kSize; i < unknowns_; ++i)
      K_(i, i) += floor;
    ldlt_.compute(K_);
    work_ = x_;
    x_ = ldlt_.solve(work_);
    // sigma^2: the residual sum yy - 2 x.b + x^T B x per degree of freedom; standard errors
    // from (K^-1)_ii, column by column (no allocation: unit_ and work_ are sized).
    work_.noalias() = B_ * x_;
    const double residual = std::max(0.0, yy_ - 2.0 * x_.dot(b_) + x_.dot(work_));
    for (int i = 0; i < kSize; ++i) {
      e_(i) = 1.0 + x_(i);
      effect_(i) = motion_(i) > 0.0 ? std::abs(x_(i)) : 0.0;
    }
    // Degrees of freedom: 3 equations per observation with a contact, less the unknowns
    // fitted (the observed deltas and the drag; an unobserved delta is pinned at d = 0).
    const int fittedUnknowns = observedCount() + (options_.drag && fitted_ > 0 ? 2 : 0);
    const double dof =
        std::max(1.0, 3.0 * static_cast<double>(fitted_) - static_cast<double>(fittedUnknowns));
    const double sigma2 = residual / dof;
    for (int i = 0; i < kSize; ++i) {
      z_(i) = 0.0;
      if (!(motion_(i) > 0.0)) continue;
      unit_.setZero();
      unit_(i) = 1.0;
      work_ = ldlt_.solve(unit_);
      const double sd = std::sqrt(sigma2 * std::max(work_(i), 0.0));
      if (sd > 0.0) z_(i) = -x_(i) / sd;
    }
    dirty_ = false;
  }

  AnomalyScoreOptions options_;
  double length_ = 1.0;
  int unknowns_ = kSize;
  Rows centers_;
  Eigen::MatrixXd B_;                              // accumulated C^T C
  Eigen::VectorXd b_;                              // accumulated C^T y
  double yy_ = 0.0;                                // accumulated y^T y
  Eigen::Matrix<double, 3, Eigen::Dynamic> cols_;  // one observation's regressors (scratch)
  Eigen::VectorXd motion_, contact_, share_;       // m_i, sum a_i, n_i (scratch)
  std::vector<int> active_;                        // observe()'s scratch: the columns in use
  long observations_ = 0;
  long fitted_ = 0;  // observations with a contact: 3 equations each
  mutable bool dirty_ = true;
  mutable Eigen::MatrixXd K_;
  mutable Eigen::VectorXd x_, work_, unit_, e_, effect_, z_;
  mutable Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace deltaarray
