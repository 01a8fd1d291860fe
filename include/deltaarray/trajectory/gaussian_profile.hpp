#pragma once
/// @file
/// The learned z profile of the paper (Sec. V): normalized weighted Gaussians over one cycle.

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "deltaarray/core/error.hpp"
#include "deltaarray/trajectory/cycle_sample.hpp"
#include "deltaarray/trajectory/cyclic_trajectory_traits.hpp"
#include "deltaarray/trajectory/ellipse.hpp"

namespace deltaarray {

/// z_w(s) = sum_i w_i N(s - mu_i, sigma) / sum_i N(s - mu_i, sigma)  (paper Sec. V)
///
/// s = psi / (2 pi) is the cycle fraction, the centres mu_i = i / N are equally spaced, and
/// time loops at the end of each cycle. So that the loop is smooth (z and all derivatives
/// continuous across s = 1), each Gaussian is summed over its images in the neighbouring
/// cycles, N(d) = sum_k exp(-(d + k)^2 / (2 sigma^2)) for |k| <= K, with K large enough that
/// the dropped images weigh less than 1e-17 of the nearest one (K = 0, the nearest image
/// only, for sigma below about 0.056 cycles; the loop is then smooth to that precision). All
/// Gaussians share one width sigma, so the normalisation constants cancel; z is a partition of
/// unity weighting of the w_i and stays within [min w, max w]. The same common factor lets the
/// evaluation divide every Gaussian by the nearest centre's, so that narrow widths, whose
/// Gaussians are all far below the smallest double between the centres, stay exact: z and its
/// derivatives match a brute-force image sum for every accepted width, [kMinWidth, 1].
///
/// @tparam N number of Gaussians (compile time, >= 2).
template <int N>
class GaussianZProfile {
  static_assert(N >= 2, "deltaarray: GaussianZProfile needs at least 2 Gaussians");

 public:
  static constexpr int kSize = N;
  using Weights = Eigen::Matrix<double, N, 1>;

  /// Default width: sigma = 1 / (2 N), half the spacing of the centres.
  static constexpr double kDefaultWidth = 0.5 / N;
  /// Narrowest accepted width, cycle fraction. Narrower profiles are steps between the
  /// centres whose derivatives (~ w / sigma^2) are no fingertip command; 1e-4 of a 0.5 s cycle
  /// is 50 us.
  static constexpr double kMinWidth = 1e-4;

  /// @param weights heights w_i at the centres, m.
  /// @param width sigma as a fraction of the cycle, in [kMinWidth, 1].
  /// @throws invalid_argument for non-finite weights or a width outside [kMinWidth, 1].
  explicit GaussianZProfile(const Weights& weights = Weights::Zero(), double width = kDefaultWidth)
      : w_(weights), sigma_(width) {
    checkAllFinite(weights, "GaussianZProfile", "weights");
    DELTAARRAY_CHECK(std::isfinite(width) && width >= kMinWidth && width <= 1.0,
                     "GaussianZProfile: width (cycle fraction) must be in ["
                         << kMinWidth << ", 1], got " << width);
    // Images k with |k| > K lie at least K + 1/2 cycles away; keep every one whose weight
    // exp(-(K + 1/2)^2 / (2 sigma^2)) could exceed 1e-17 relative to the nearest.
    images_ = std::max(0, static_cast<int>(std::ceil(8.9 * sigma_ - 0.5)));
  }

  /// Weights that sample the ellipse's z at the centres: w_i = d2 sin(2 pi mu_i).
  static Weights ellipseWeights(double d2) {
    checkFinite(d2, "GaussianZProfile::ellipseWeights", "d2");
    Weights w;
    for (int i = 0; i < N; ++i)
      w[i] = d2 * std::sin(kTwoPi * i / N);
    return w;
  }

  /// Least-squares weights that make the profile follow the samples (@p psi_k, @p z_k):
  /// minimises sum_k (z_w(psi_k) - z_k)^2 with the basis of this width. Closer to a target
  /// than sampling it at the centres (the normalised Gaussians smooth the samples).
  /// @param psi phases, rad; @param z heights, m (same length, at least N samples).
  /// @throws invalid_argument for mismatched or short inputs or non-finite values.
  static Weights fit(const Eigen::VectorXd& psi, const Eigen::VectorXd& z,
                     double width = kDefaultWidth) {
    DELTAARRAY_CHECK(psi.size() == z.size() && psi.size() >= N,
                     "GaussianZProfile::fit: expected equally many phases and heights, at least "
                         << N << ", got " << psi.size() << " and " << z.size());
    checkAllFinite(psi, "GaussianZProfile::fit", "psi");
    checkAllFinite(z, "GaussianZProfile::fit", "z");
    const GaussianZProfile basisProfile(Weights::Zero(), width);
    Eigen::MatrixXd A(psi.size(), N);
    for (Eigen::Index k = 0; k < psi.size(); ++k)
      A.row(k) = basisProfile.basis(psi[k]).transpose();
    return A.colPivHouseholderQr().solve(z);
  }

  /// The normalised basis phi_i(psi) = N_i / sum_j N_j at phase @p psi; z_w = w . phi.
  Weights basis(double psi) const {
    Weights g0, g1, g2;
    gaussians(psi, g0, g1, g2);
    return g0 / g0.sum();
  }

  const Weights& weights() const { return w_; }
  double width() const { return sigma_; }
  /// Centre of Gaussian @p i as a cycle fraction.
  static double center(int i) { return static_cast<double>(i) / N; }

  /// Replaces the weights. @throws invalid_argument for non-finite weights.
  void setWeights(const Weights& w) {
    checkAllFinite(w, "GaussianZProfile::setWeights", "weights");
    w_ = w;
  }

  /// z and its derivatives with respect to psi at phase @p psi (rad). Returns (z, z', z'').
  Eigen::Vector3d evaluate(double psi) const {
    Weights g0, g1, g2;
    gaussians(psi, g0, g1, g2);
    // z = A / B with A = w . g, B = sum g; quotient rule, then d/dpsi = (1 / 2 pi) d/ds.
    const double A0 = w_.dot(g0), A1 = w_.dot(g1), A2 = w_.dot(g2);
    const double B0 = g0.sum(), B1 = g1.sum(), B2 = g2.sum();
    const double z = A0 / B0;
    const double dz = (A1 - z * B1) / B0;
    const double ddz = (A2 - z * B2 - 2.0 * dz * B1) / B0;
    const double k1 = 1.0 / kTwoPi;
    return {z, dz * k1, ddz * k1 * k1};
  }

 private:
  // The periodised Gaussians g_i and their first two derivatives in s at phase psi.
  //
  // When the width is small enough that only the nearest image of each Gaussian matters
  // (images_ == 0), the N exponentials of equally spaced centres follow a recurrence: going
  // one centre further, the exponent changes by a term that itself changes by a constant, so
  // two exponentials per direction replace N. Every Gaussian is divided by the nearest
  // centre's (a factor common to all, which z and its derivatives do not see), so the largest
  // is 1 and the ratios are <= 1: nothing underflows that matters, nothing overflows.
  void gaussians(double psi, Weights& g0, Weights& g1, Weights& g2) const {
    double s = psi / kTwoPi;
    s -= std::floor(s);
    const double invs2 = 1.0 / (sigma_ * sigma_);
    const double h = 1.0 / N;
    auto store = [&](int i, double x, double e) {
      g0[i] = e;
      g1[i] = -x * invs2 * e;
      g2[i] = (x * x * invs2 - 1.0) * invs2 * e;
    };
    if (images_ == 0) {
      const int i0 = static_cast<int>(std::lround(s * N)) % N;  // nearest centre
      double d0 = s - center(i0);
      d0 -= std::round(d0);   // in [-h/2, h/2]
      const double e0 = 1.0;  // exp(-d0^2 / (2 sigma^2)), divided out
      store(i0, d0, e0);
      const double q = std::exp(-h * h * invs2);  // second-order ratio
      // Centre i0 + j is at offset d0 - j h, which is its nearest image while it lies in
      // [-1/2, 1/2]. For even N the opposite centre (j = N / 2) is nearest going up when
      // d0 >= 0 and going down when d0 < 0; for odd N both ways hold (N - 1) / 2 centres.
      const int up = (N % 2 == 0 && d0 < 0.0) ? N / 2 - 1 : N / 2, down = N - 1 - up;
      double e = e0, r = std::exp((d0 * h - 0.5 * h * h) * invs2);
      for (int j = 1; j <= up; ++j) {
        e *= r;
        r *= q;
        store((i0 + j) % N, d0 - j * h, e);
      }
      e = e0;
      r = std::exp((-d0 * h - 0.5 * h * h) * invs2);
      for (int j = 1; j <= down; ++j) {
        e *= r;
        r *= q;
        store((i0 - j + N) % N, d0 + j * h, e);
      }
      return;
    }
    for (int i = 0; i < N; ++i) {
      double d = s - center(i);
      d -= std::round(d);  // nearest image first, in [-1/2, 1/2]
      double a0 = 0, a1 = 0, a2 = 0;
      for (int k = -images_; k <= images_; ++k) {
        const double x = d + k;
        const double e = std::exp(-0.5 * x * x * invs2);
        a0 += e;
        a1 += -x * invs2 * e;
        a2 += (x * x * invs2 - 1.0) * invs2 * e;
      }
      g0[i] = a0;
      g1[i] = a1;
      g2[i] = a2;
    }
  }

  Weights w_;
  double sigma_;
  int images_ = 1;
};

/// The paper's learned gait (Sec. V): x and y of the ellipse, z from a Gaussian profile.
///
/// @tparam N number of Gaussians in the z profile.
template <int N>
class GaussianZTrajectory {
 public:
  using Profile = GaussianZProfile<N>;

  /// @param xy the ellipse whose horizontal motion (d1, period) is kept; its d2 is unused.
  /// @param z the vertical profile.
  GaussianZTrajectory(const Ellipse& xy, const Profile& z) : xy_(xy), z_(z) {}

  /// The ellipse itself, in Gaussian form (weights sampled from its z): the starting point of
  /// the paper's learning.
  static GaussianZTrajectory fromEllipse(const Ellipse& e, double width = Profile::kDefaultWidth) {
    return GaussianZTrajectory(e, Profile(Profile::ellipseWeights(e.lift()), width));
  }

  double period() const { return xy_.period(); }
  double stroke() const { return xy_.stroke(); }
  const Ellipse& ellipse() const { return xy_; }
  const Profile& profile() const { return z_; }
  Profile& profile() { return z_; }

  CycleSample sample(double psi) const {
    CycleSample out = xy_.sample(psi);
    const Eigen::Vector3d z = z_.evaluate(psi);
    out.z = z[0];
    out.dz = z[1];
    out.ddz = z[2];
    return out;
  }

 private:
  Ellipse xy_;
  Profile z_;
};

static_assert(is_cyclic_trajectory_v<GaussianZTrajectory<2>>,
              "deltaarray: GaussianZTrajectory must be a CyclicTrajectory");

}  // namespace deltaarray
