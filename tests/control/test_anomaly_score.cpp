// The per-delta anomaly score (control/anomaly_score.hpp) on synthetic data with a known
// truth: object motion generated from the model itself, some deltas dead. With commands that
// differ between deltas the dead ones rank first; with a rigid command nothing is observable
// and every score stays 0. Also the contact recorder and the top-k hit counts. The monitor
// (AnomalyMonitor) on a kinematic world is in test_control_loops.cpp.
#include <deltaarray/control/anomaly_score.hpp>
#include <deltaarray/control/control.hpp>
#include <deltaarray/core/core.hpp>
#include <deltaarray/field/field.hpp>
#include <deltaarray/gait/gait.hpp>
#include <deltaarray/grid/grid.hpp>
#include <deltaarray/sim/object.hpp>
#include <deltaarray/trajectory/trajectory.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "test_support.hpp"

namespace anomaly_score_test {

namespace da = deltaarray;
using da::Twist2;
using da::Vec2;
using Grid = da::HexGrid<8, 8>;
using Score = da::DeltaAnomalyScore<Grid>;
using Rows = Eigen::Matrix<double, Eigen::Dynamic, 2>;
constexpr int kN = Grid::kSize;

// The model's own response: the twist z = (v, omega L) of the weighted rigid fit G z = h of
// the commands u over the live contacts (weight w_i = a_i n_i, n_i their load shares about c).
Twist2 respond(const Rows& u, const Eigen::VectorXd& live, const Grid& g, const Vec2& c, double L) {
  Rows pts(kN, 2);
  for (int i = 0; i < kN; ++i)
    pts.row(i) = g.center(i).transpose();
  Eigen::VectorXd n(kN);
  da::loadShares(c, pts, live, n);
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int i = 0; i < kN; ++i) {
    if (live(i) == 0.0) continue;
    const Vec2 r = g.center(i) - c;
    const Eigen::Vector3d jx(1.0, 0.0, -r.y() / L), jy(0.0, 1.0, r.x() / L);
    const double w = live(i) * n(i);
    G += w * (jx * jx.transpose() + jy * jy.transpose());
    h += w * (u(i, 0) * jx + u(i, 1) * jy);
  }
  const Eigen::Vector3d z = G.ldlt().solve(h);
  return Twist2(Vec2(z(0), z(1)), z(2) / L);
}

struct Synthetic {
  Grid grid;
  Vec2 center = grid.bounds().center();
  std::vector<int> contact;  // the deltas under the object
  std::vector<int> dead = {};
};

// Deltas within 1.6 spacings of the centre (a 10-cell plate), and three of them dead. (Not
// contacts 1, 4 and 7: without them the plain planar fit puts the centre exactly on the line of
// four of the live ones, which carry it all, and the other three live contacts carry nothing,
// so they look as dead as the dead. loadShares() used to hide that by sharing equally.)
Synthetic plate() {
  Synthetic s;
  for (int i = 0; i < kN; ++i)
    if ((s.grid.center(i) - s.center).norm() < 1.6 * s.grid.spacing()) s.contact.push_back(i);
  s.dead = {s.contact[1], s.contact[4], s.contact[8]};
  return s;
}

// Feeds @p observations observations of a twist command (v, omega about the centre) plus a
// per-delta probe of @p probe m/s (a fresh random direction each time), the object responding
// as the model says with the dead deltas absent.
void feed(Score& score, const Synthetic& s, int observations, double probe, std::uint64_t seed,
          double lag = 1.0) {
  da::Rng rng(seed);
  Rows u = Rows::Zero(kN, 2);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kN), live = w;
  for (int i : s.contact)
    w(i) = live(i) = 1.0;
  for (int i : s.dead)
    live(i) = 0.0;
  for (int k = 0; k < observations; ++k) {
    const Twist2 command(Vec2(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)),
                         rng.uniform(-0.3, 0.3));
    for (int i : s.contact) {
      const double a = rng.uniform(0.0, da::kTwoPi);
      u.row(i) =
          (command.velocityAt(s.grid.center(i) - s.center) + probe * Vec2(std::cos(a), std::sin(a)))
              .transpose();
    }
    Twist2 object = respond(u, live, s.grid, s.center, s.grid.spacing());
    object.v *= lag;
    object.omega *= lag;
    score.observe(s.center, object, u, w);
  }
}

bool isDead(const Synthetic& s, int i) {
  return std::find(s.dead.begin(), s.dead.end(), i) != s.dead.end();
}

TEST(DeltaAnomalyScore, DeadDeltasRankFirstUnderNonRigidCommands) {
  // The probe's share of the command (0.02 of ~0.05 m/s) is all the information there is;
  // the dead deltas' load goes to the live ones, which the score does not know. With and
  // without the free drag.
  for (bool drag : {false, true}) {
    const Synthetic s = plate();
    da::AnomalyScoreOptions o;
    o.drag = drag;
    Score score(s.grid, o);
    feed(score, s, 60, 0.02, 3);
    const std::vector<int> ranking = score.ranking();
    ASSERT_EQ(ranking.size(), s.contact.size());
    std::vector<int> top(ranking.begin(), ranking.begin() + 3);
    std::sort(top.begin(), top.end());
    EXPECT_EQ(top, s.dead);
    // e is relative within each set of co-observed deltas (the gauge, see the header): the
    // dead ones lie far below every healthy one, and many standard errors below 1. (Dead:
    // 0.28-0.30 here, because the score gives them the load the live ones carry in truth.
    // The bounds were 0.25 and a gap of 0.7 while loadShares() shared the truth's load
    // equally, issue 25. Over all 100 sets of three dead whose live contacts each carry
    // > 0.3, the dead rank first in every one.)
    double deadE = -1e9, healthyE = 1e9, deadZ = 1e9, healthyZ = -1e9;
    for (int i : s.contact) {
      const double e = score.effectiveness()(i), z = score.scores()(i);
      EXPECT_TRUE(score.excited(i)) << i;
      EXPECT_NEAR(score.effect()(i), std::abs(1.0 - e), 1e-12);
      if (isDead(s, i)) {
        deadE = std::max(deadE, e), deadZ = std::min(deadZ, z);
        EXPECT_LT(e, 0.35) << "dead delta " << i;
      } else {
        healthyE = std::min(healthyE, e), healthyZ = std::max(healthyZ, z);
        EXPECT_GT(e, 0.75) << "healthy delta " << i;
      }
    }
    EXPECT_GT(healthyE - deadE, 0.6);
    EXPECT_GT(deadZ, 5.0);
    EXPECT_GT(deadZ, 2.0 * healthyZ);
    EXPECT_LT(score.drag().norm(), 0.05);  // the data need no drag
    const da::TopKHits hits = da::topKHits(ranking, s.dead, 3);
    EXPECT_EQ(hits.hits, 3);
    EXPECT_DOUBLE_EQ(hits.hitRate(), 1.0);
    EXPECT_DOUBLE_EQ(hits.precision(), 1.0);
  }
}

TEST(DeltaAnomalyScore, RigidCommandsAreUnobservable) {
  // The live deltas alone reproduce a rigid command: every regressor is zero whatever the
  // object does, so nothing is excited and every score stays at 0 although three deltas are
  // dead.
  const Synthetic s = plate();
  Score score(s.grid);
  feed(score, s, 40, 0.0, 4);
  for (int i = 0; i < kN; ++i) {
    EXPECT_LT(std::abs(score.scores()(i)), 1e-9) << i;  // rounding only
    EXPECT_NEAR(score.effectiveness()(i), 1.0, 1e-12) << i;
    EXPECT_LT(score.excitation(i), 1e-20) << i;
    EXPECT_FALSE(score.excited(i)) << i;
  }
  EXPECT_EQ(score.observedCount(), static_cast<int>(s.contact.size()));
}

TEST(DeltaAnomalyScore, TheDragMeasuresACommonLag) {
  // An object that moves at 70 % of what its live deltas ask: the free drag takes the 30 %
  // and the dead deltas still rank first.
  const Synthetic s = plate();
  da::AnomalyScoreOptions o;
  o.drag = true;
  Score score(s.grid, o);
  feed(score, s, 60, 0.02, 5, 0.7);
  EXPECT_NEAR(score.drag().x(), 0.3, 0.05);
  EXPECT_NEAR(score.drag().y(), 0.3, 0.05);
  std::vector<int> top = score.ranking();
  top.resize(3);
  std::sort(top.begin(), top.end());
  EXPECT_EQ(top, s.dead);
}

TEST(DeltaAnomalyScore, RegressorsAreTheModelsColumns) {
  // Three deltas in contact, one observation, against the file comment's formulas (equal
  // load shares, with the drag).
  const Grid grid;
  da::AnomalyScoreOptions o;
  o.lengthScale = 0.05;
  o.loadSharing = false;
  o.drag = true;
  Score score(grid, o);
  Rows u = Rows::Zero(kN, 2), pts = Rows::Zero(kN, 2);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kN);
  const Vec2 c(0.1, 0.1);
  const Twist2 object(Vec2(0.01, -0.004), 0.2);
  const int idx[3] = {10, 11, 20};
  pts.row(10) << 0.12, 0.09;
  pts.row(11) << 0.08, 0.13;
  pts.row(20) << 0.09, 0.08;
  u.row(10) << 0.03, 0.001;
  u.row(11) << 0.004, 0.002;
  u.row(20) << -0.01, 0.02;
  w(10) = 1.0;
  w(11) = 0.5;
  w(20) = 0.25;
  score.observe(c, object, pts, u, w);
  const double L = 0.05;
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int i : idx) {
    const Vec2 r = pts.row(i).transpose() - c;
    const Eigen::Vector3d jx(1.0, 0.0, -r.y() / L), jy(0.0, 1.0, r.x() / L);
    G += w(i) * (jx * jx.transpose() + jy * jy.transpose());
    h += w(i) * (u(i, 0) * jx + u(i, 1) * jy);
  }
  const Eigen::Vector3d zh = G.inverse() * h;
  const Eigen::Vector3d y = G * Eigen::Vector3d(0.01, -0.004, 0.2 * L) - h;
  Eigen::Matrix<double, 3, 5> C;
  for (int k = 0; k < 3; ++k) {
    const int i = idx[k];
    const Vec2 r = pts.row(i).transpose() - c;
    const Vec2 s = u.row(i).transpose() - (Vec2(zh(0), zh(1)) + zh(2) / L * Vec2(-r.y(), r.x()));
    C.col(k) << w(i) * s.x(), w(i) * s.y(), w(i) * (r.x() * s.y() - r.y() * s.x()) / L;
  }
  C.col(3) = -G * Eigen::Vector3d(zh(0), zh(1), 0.0);
  C.col(4) = -G * Eigen::Vector3d(0.0, 0.0, zh(2));
  EXPECT_LT((C.leftCols<3>().rowwise().sum()).norm(), 1e-15);  // a fit's residuals balance
  const int at[5] = {10, 11, 20, kN, kN + 1};
  const Eigen::Matrix<double, 5, 5> B = C.transpose() * C;
  const Eigen::Matrix<double, 5, 1> b = C.transpose() * y;
  for (int p = 0; p < 5; ++p) {
    EXPECT_NEAR(score.normalVector()(at[p]), b(p), 1e-16) << at[p];
    for (int q = 0; q < 5; ++q)
      EXPECT_NEAR(score.normalMatrix()(at[p], at[q]), B(p, q), 1e-16) << at[p] << ", " << at[q];
  }
  EXPECT_NEAR(score.normalMatrix().cwiseAbs().sum(), B.cwiseAbs().sum(), 1e-15);  // no others
  EXPECT_DOUBLE_EQ(score.commandedMotion(11), 0.5 * u.row(11).squaredNorm());
  EXPECT_DOUBLE_EQ(score.contact(20), 0.25);
  EXPECT_EQ(score.observations(), 1);
}

TEST(LoadShares, BalanceTheWeightAndTheMomentsAboutTheCentre) {
  const Vec2 c(0.1, 0.1);
  Rows pts(5, 2);
  pts << 0.13, 0.1, 0.07, 0.1, 0.1, 0.13, 0.1, 0.07, 0.2, 0.2;
  Eigen::VectorXd w(5), n(5);
  w << 1.0, 1.0, 1.0, 1.0, 0.0;
  da::loadShares(c, pts, w, n);  // symmetric: equal shares; no weight: no share
  EXPECT_LT((n - Eigen::Vector<double, 5>(1, 1, 1, 1, 0)).norm(), 1e-12);
  // Off centre: the near contacts carry more; the weight and the moments balance.
  pts.row(4) << 0.16, 0.12;
  w << 1.0, 0.5, 1.0, 1.0, 1.0;
  da::loadShares(c, pts, w, n);
  EXPECT_NEAR(w.dot(n), w.sum(), 1e-12);
  Vec2 moment = Vec2::Zero();
  for (int i = 0; i < 5; ++i)
    moment += w(i) * n(i) * (pts.row(i).transpose() - c);
  EXPECT_LT(moment.norm(), 1e-14);
  EXPECT_LT(n(4), n(1));
  // A contact far beyond the others would need a negative share: it is dropped (the object
  // pivots off it) and the rest refitted.
  pts.row(4) << 0.4, 0.1;
  da::loadShares(c, pts, w, n);
  EXPECT_EQ(n(4), 0.0);
  EXPECT_NEAR(w.dot(n), w.sum(), 1e-12);
  // Colinear contacts with the centre on their line: the plane along the line,
  // n = 1.5 - 0.5 t at t = -1 .. 3 tenths of a diagonal from the centre (weight and moment).
  pts << 0.0, 0.0, 0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.4, 0.4;
  w.setOnes();
  da::loadShares(c, pts, w, n);
  EXPECT_LT((n - Eigen::Vector<double, 5>(2.0, 1.5, 1.0, 0.5, 0.0)).norm(), 1e-12) << n.transpose();
  // The centre off their line: the object tips, no share balances it; equal shares.
  da::loadShares(Vec2(0.1, 0.1002), pts, w, n);
  EXPECT_EQ(n, Eigen::VectorXd::Ones(5));
}

// Issue 25 (D5): a row of contacts, one beside it, the centre 0.2 mm off the row above its
// end contact. The plain fit loads the far end of the row negatively; dropping it and
// refitting used to leave a colinear remainder, and then every contact came back at share 1.
// The equilibrium: only the row's end contact and the one beside it carry the object (the
// two at x = 0.01, the centre between them on their line), n_end y_end + n_side y_side = 0
// and n_end + n_side = 5: n_side = 5 * 0.2 mm / 10 mm = 0.1; the rest pivot off.
TEST(LoadShares, AContactDroppedIsNotBroughtBackWhenTheRestAreColinear) {
  Rows pts(5, 2);
  pts << -0.02, 0.0, -0.01, 0.0, 0.0, 0.0, 0.01, 0.0, 0.01, 0.01;
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(5);
  Eigen::VectorXd n(5);
  da::loadShares(Vec2(0.01, 0.0002), pts, w, n);
  EXPECT_LT((n - Eigen::Vector<double, 5>(0.0, 0.0, 0.0, 4.9, 0.1)).norm(), 1e-12) << n.transpose();
  // Seeded random contact sets beside a row, the centre 0.2 mm off it: wherever the shares
  // are not the equal fallback they balance the weight and the moments, and they are the
  // fallback only where no equilibrium exists (the centre outside the contacts' hull).
  da::Rng rng(25);
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 3 + trial % 5;
    Rows p(k, 2);
    for (int i = 0; i < k; ++i)
      p.row(i) << rng.uniform(-0.01, 0.01), i < k - 1 - trial % 2 ? 0.0 : rng.uniform(-0.01, 0.01);
    const Vec2 c(rng.uniform(-0.01, 0.01), trial % 3 == 0 ? -0.0002 : 0.0002);
    const Eigen::VectorXd a = Eigen::VectorXd::Ones(k);
    Eigen::VectorXd m(k);
    da::loadShares(c, p, a, m);
    bool outside = false;  // some line through c has every contact strictly on one side
    for (int i = 0; i < k; ++i) {
      const Vec2 r = p.row(i).transpose() - c;
      for (const Vec2& side : {Vec2(-r.y(), r.x()), Vec2(r.y(), -r.x())}) {
        for (double tilt : {1e-9, -1e-9}) {
          const Vec2 u = side + tilt * r;
          bool all = true;
          for (int j = 0; j < k; ++j)
            all = all && u.dot(p.row(j).transpose() - c) < 0.0;
          outside = outside || all;
        }
      }
    }
    if (outside) {
      EXPECT_EQ(m, Eigen::VectorXd::Ones(k)) << "trial " << trial;
      continue;
    }
    Vec2 moment = Vec2::Zero();
    for (int i = 0; i < k; ++i)
      moment += m(i) * (p.row(i).transpose() - c);
    EXPECT_GE(m.minCoeff(), 0.0) << "trial " << trial;
    EXPECT_NEAR(m.sum(), k, 1e-11) << "trial " << trial;
    EXPECT_LT(moment.norm(), 1e-13) << "trial " << trial << ": " << m.transpose();
  }
}

// Issue 25 (D5): the residual's degrees of freedom are 3 per observation with a contact less
// the unknowns fitted. 30 contactless observations used to add 90 (every score times 1.49
// after 20 observed ones) and the grid's never-observed deltas counted as unknowns.
TEST(DeltaAnomalyScore, OnlyObservationsWithContactAndObservedDeltasCountAsDegreesOfFreedom) {
  for (bool drag : {false, true}) {
    const Synthetic s = plate();
    da::AnomalyScoreOptions o;
    o.drag = drag;
    Score score(s.grid, o);
    feed(score, s, 20, 0.02, 11, 0.9);
    const Eigen::VectorXd before = score.scores();
    ASSERT_GT(before.cwiseAbs().maxCoeff(), 0.0);
    const Rows none = Rows::Zero(kN, 2);
    for (int k = 0; k < 30; ++k)
      score.observe(s.center, Twist2(Vec2(0.01, 0.0), 0.1), none, Eigen::VectorXd::Zero(kN));
    EXPECT_EQ(score.observations(), 50);
    EXPECT_EQ(score.scores(), before) << "drag " << drag;
    // The same observations in a grid of 16 deltas (rows 0 .. 8 for the plate's contacts,
    // the same points and length scale): the same scores, to rounding, although the grid of
    // 64 has 55 deltas never observed.
    using Small = da::HexGrid<4, 4>;
    da::AnomalyScoreOptions so = o;
    so.lengthScale = s.grid.spacing();
    da::DeltaAnomalyScore<Small> small(Small{}, so);
    Score big(s.grid, so);
    da::Rng rng(12);
    const int m = static_cast<int>(s.contact.size());
    for (int k = 0; k < 20; ++k) {
      Rows u = Rows::Zero(kN, 2), pts = Rows::Zero(kN, 2);
      Rows us = Rows::Zero(Small::kSize, 2), ps = Rows::Zero(Small::kSize, 2);
      Eigen::VectorXd w = Eigen::VectorXd::Zero(kN), ws = Eigen::VectorXd::Zero(Small::kSize);
      for (int j = 0; j < m; ++j) {
        const int i = s.contact[static_cast<std::size_t>(j)];
        u.row(i) << rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05);
        pts.row(i) = s.grid.center(i).transpose();
        w(i) = 1.0;
        us.row(j) = u.row(i);
        ps.row(j) = pts.row(i);
        ws(j) = 1.0;
      }
      const Twist2 object(Vec2(rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)),
                          rng.uniform(-0.1, 0.1));
      big.observe(s.center, object, pts, u, w);
      small.observe(s.center, object, ps, us, ws);
    }
    for (int j = 0; j < m; ++j) {
      const double z = big.scores()(s.contact[static_cast<std::size_t>(j)]);
      EXPECT_NEAR(small.scores()(j), z, 1e-9 * std::abs(z)) << "drag " << drag << " " << j;
    }
  }
}

// Issue 25 (D3): extreme finite input (1e200 m/s) made the effectiveness NaN; input outside
// the documented physical range is rejected by name, and input at its edge stays finite.
TEST(DeltaAnomalyScore, InputOutsideThePhysicalRangeIsRejected) {
  const Synthetic s = plate();
  Score score(s.grid);
  Rows u = Rows::Zero(kN, 2);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kN);
  for (int i : s.contact)
    w(i) = 1.0;
  u(s.contact[0], 0) = 1e200;
  da::test::expectInvalid([&] { score.observe(s.center, Twist2(), u, w); },
                          "commanded speed of delta");
  u(s.contact[0], 0) = 0.0;
  da::test::expectInvalid([&] { score.observe(s.center, Twist2(Vec2(1e200, 0.0), 0.0), u, w); },
                          "object motion must be within");
  da::test::expectInvalid([&] { score.observe(s.center, Twist2(Vec2::Zero(), 1e200), u, w); },
                          "object motion must be within");
  Rows far(kN, 2);
  for (int i = 0; i < kN; ++i)
    far.row(i) = s.grid.center(i).transpose();
  far(s.contact[1], 1) = 1e200;
  da::test::expectInvalid([&] { score.observe(s.center, Twist2(), far, u, w); }, "m of the center");
  EXPECT_EQ(score.observations(), 0);
  da::AnomalyScoreOptions o;
  o.lengthScale = 1e-9;
  da::test::expectInvalid([&] { Score bad(s.grid, o); }, "length scale L must be in");
  // At the edge of the range: finite results.
  da::Rng rng(13);
  for (int k = 0; k < 10; ++k) {
    for (int i : s.contact) {
      const double a = rng.uniform(0.0, da::kTwoPi);
      u.row(i) << 0.999 * Score::kMaxSpeed * std::cos(a), 0.999 * Score::kMaxSpeed * std::sin(a);
    }
    score.observe(s.center, Twist2(Vec2(Score::kMaxSpeed, 0.0), Score::kMaxTurnRate), u, w);
  }
  EXPECT_TRUE(score.effectiveness().allFinite());
  EXPECT_TRUE(score.scores().allFinite());
}

TEST(DeltaAnomalyScore, UnobservedDeltasScoreZeroAndAreNotRanked) {
  const Synthetic s = plate();
  Score score(s.grid);
  EXPECT_EQ(score.observedCount(), 0);
  EXPECT_TRUE(score.ranking().empty());
  EXPECT_EQ(score.scores(), Eigen::VectorXd::Zero(kN));
  EXPECT_EQ(score.effectiveness(), Eigen::VectorXd::Ones(kN));
  feed(score, s, 20, 0.02, 6);
  const std::vector<int> ranking = score.ranking();
  for (int i = 0; i < kN; ++i) {
    const bool in = std::find(s.contact.begin(), s.contact.end(), i) != s.contact.end();
    EXPECT_EQ(score.observed(i), in) << i;
    EXPECT_EQ(std::find(ranking.begin(), ranking.end(), i) != ranking.end(), in) << i;
    if (!in) {
      EXPECT_EQ(score.scores()(i), 0.0);
      EXPECT_EQ(score.effectiveness()(i), 1.0);
      EXPECT_EQ(score.excitation(i), 0.0);
    }
  }
  for (std::size_t k = 1; k < ranking.size(); ++k)
    EXPECT_GE(score.scores()(ranking[k - 1]), score.scores()(ranking[k]));
  score.reset();
  EXPECT_EQ(score.observedCount(), 0);
  EXPECT_EQ(score.observations(), 0);
  EXPECT_EQ(score.scores(), Eigen::VectorXd::Zero(kN));
}

TEST(DeltaAnomalyScore, BadInputIsRejectedWithClearMessages) {
  using da::test::expectInvalid;
  const Grid grid;
  da::AnomalyScoreOptions o;
  o.ridge = -1.0;
  expectInvalid([&] { Score s(grid, o); },
                "DeltaAnomalyScore: options.ridge must be finite and > 0, got -1");
  o.ridge = 0.0;
  expectInvalid([&] { Score s(grid, o); }, "options.ridge must be finite and > 0, got 0");
  o = {};
  o.lengthScale = da::test::kNaN;
  expectInvalid([&] { Score s(grid, o); }, "options.lengthScale (m) must be finite and >= 0");
  o = {};
  o.minExcitation = -0.1;
  expectInvalid([&] { Score s(grid, o); }, "options.minExcitation must be finite and >= 0");

  Score score(grid);
  Rows u = Rows::Zero(kN, 2);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kN);
  const Vec2 c(0.1, 0.1);
  expectInvalid([&] { score.observe(c, Twist2(), Rows::Zero(kN - 1, 2), w); },
                "DeltaAnomalyScore::observe: commanded must be 64 x 2, got 63 x 2");
  expectInvalid([&] { score.observe(c, Twist2(), u, Eigen::VectorXd::Zero(3)); },
                "DeltaAnomalyScore::observe: weights must have 64 entries, got 3");
  expectInvalid([&] { score.observe(c, Twist2(), Rows::Zero(2, 2), u, w); },
                "points must be 64 x 2, got 2 x 2");
  expectInvalid([&] { score.observe(Vec2(da::test::kNaN, 0.0), Twist2(), u, w); },
                "DeltaAnomalyScore::observe: center (m) must be finite");
  expectInvalid([&] { score.observe(c, Twist2(Vec2::Zero(), da::test::kInf), u, w); },
                "DeltaAnomalyScore::observe: object motion must be finite, got (0, 0; inf)");
  w(3) = 1.5;
  expectInvalid([&] { score.observe(c, Twist2(), u, w); },
                "DeltaAnomalyScore::observe: weight of delta 3 must be in [0, 1], got 1.5");
  w(3) = 1.0;
  u(3, 1) = da::test::kNaN;
  expectInvalid(
      [&] { score.observe(c, Twist2(), u, w); },
      "DeltaAnomalyScore::observe: commanded motion of delta 3 must be finite, got (0, nan) m/s");
  u(3, 1) = 0.0;
  Rows pts = Rows::Zero(kN, 2);
  pts(3, 0) = da::test::kInf;
  expectInvalid([&] { score.observe(c, Twist2(), pts, u, w); }, "point of delta 3 must be finite");
  EXPECT_EQ(score.observations(), 0);  // nothing was half-taken
  EXPECT_EQ(score.normalMatrix().cwiseAbs().maxCoeff(), 0.0);
  expectInvalid([&] { score.observed(64); },
                "DeltaAnomalyScore::observed: delta index must be in [0, 64), got 64");
  expectInvalid([&] { da::topKHits({1, 2}, {1}, -1); }, "topKHits: k must be >= 0, got -1");
}

TEST(TopKHits, CountsObservedTruthsInTheTopK) {
  const std::vector<int> ranking = {7, 3, 9, 1, 4};
  const da::TopKHits h = da::topKHits(ranking, {3, 4, 60}, 2);  // 60 never observed
  EXPECT_EQ(h.truths, 2);
  EXPECT_EQ(h.hits, 1);
  EXPECT_EQ(h.candidates, 5);
  EXPECT_DOUBLE_EQ(h.hitRate(), 0.5);
  EXPECT_DOUBLE_EQ(h.precision(), 0.5);
  EXPECT_DOUBLE_EQ(h.chance(), 0.4);
  EXPECT_DOUBLE_EQ(da::topKHits(ranking, {3, 4}, 10).chance(), 1.0);
  EXPECT_DOUBLE_EQ(da::topKHits(ranking, {3, 4}, 10).precision(), 2.0 / 5.0);
  EXPECT_TRUE(std::isnan(da::topKHits(ranking, {60}, 2).hitRate()));
  EXPECT_TRUE(std::isnan(da::topKHits({}, {1}, 2).chance()));
}

using Controller = da::ArrayController<Grid, da::TwoPhase, da::Ellipse, da::UniformField>;

TEST(ContactCommandRecorder, IntegratesTheStanceOfTheDeltasUnderTheObject) {
  // A uniform field V: over the first half period group 0 is in stance (z = d2 sin(psi) > 0)
  // and its fingertips travel 2 d1' along V, d1' = |V| / omega, at a mean (2 / pi) |V|;
  // group 1 is in its swing. Deltas off the footprint never count.
  const Vec2 V(0.03, -0.02);
  const da::Ellipse gait({0.008, 0.004, 0.5});
  const Controller c(Grid{}, da::TwoPhase{}, gait, da::UniformField(V));
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.12, 0.12, 0.01, 0.1);
  da::ContactCommandRecorder<Controller> rec(c, plate);
  const da::Pose2 pose(c.grid().bounds().center(), 0.3);
  rec.start(0.0, pose);
  for (int k = 1; k <= 5; ++k)
    rec.record(da::UniformField(V), 0.05 * k, pose);
  EXPECT_DOUBLE_EQ(rec.window(), 0.25);
  const double omega = da::kTwoPi / 0.5, stroke = V.norm() / omega;
  int inStance = 0, off = 0;
  for (int i = 0; i < kN; ++i) {
    const Vec2 p = c.grid().center(i);
    // Fingertips within a stroke of the edge may cross it; test the clear cases.
    const double inside = plate.footprintSignedDistance(pose.position(), pose.yaw, p);
    if (inside < -stroke) {
      EXPECT_EQ(rec.weights()(i), 0.0) << i;
      EXPECT_EQ(rec.commanded().row(i).norm(), 0.0) << i;
      EXPECT_EQ(rec.points().row(i), c.restPoint(i).head<2>().transpose()) << i;
      ++off;
      continue;
    }
    if (inside < stroke) continue;
    if (c.group(i) == 0) {
      ++inStance;
      EXPECT_NEAR(rec.weights()(i), 1.0, 1e-12) << i;
      EXPECT_LT((rec.displacement().row(i).transpose() - 2.0 * stroke * V.normalized()).norm(),
                2e-3 * stroke)
          << i;
      EXPECT_LT((rec.commanded().row(i).transpose() - (2.0 / da::kPi) * V).norm(), 2e-3 * V.norm())
          << i;
      EXPECT_LT((rec.points().row(i).transpose() - p).norm(), 1e-3 * stroke) << i;
    } else {
      EXPECT_EQ(rec.weights()(i), 0.0) << i;
    }
  }
  EXPECT_GE(inStance, 4);
  EXPECT_GE(off, 20);
  rec.clear();
  EXPECT_EQ(rec.window(), 0.0);
  EXPECT_EQ(rec.weights().sum(), 0.0);
  // The next half period is group 1's stance.
  for (int k = 6; k <= 10; ++k)
    rec.record(da::UniformField(V), 0.05 * k, pose);
  for (int i = 0; i < kN; ++i) {
    if (plate.footprintSignedDistance(pose.position(), pose.yaw, c.grid().center(i)) > stroke) {
      EXPECT_NEAR(rec.weights()(i), c.group(i) == 1 ? 1.0 : 0.0, 1e-12) << i;
    }
  }
}

TEST(ContactCommandRecorder, BadInputIsRejected) {
  using da::test::expectInvalid;
  const Controller c(Grid{}, da::TwoPhase{}, da::Ellipse{}, da::UniformField(Vec2(0.01, 0.0)));
  const da::ObjectSpec plate = da::ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);
  expectInvalid([&] { da::ContactCommandRecorder<Controller> r(c, plate, 0); },
                "ContactCommandRecorder: substeps must be >= 1, got 0");
  expectInvalid([&] { da::ContactCommandRecorder<Controller> r(c, plate, 10, da::test::kNaN); },
                "ContactCommandRecorder: zContact (m) must be finite");
  da::ContactCommandRecorder<Controller> rec(c, plate);
  const da::Pose2 pose(0.15, 0.13, 0.0);
  rec.start(0.0, pose);
  rec.record(c.field(), 0.05, pose);
  expectInvalid([&] { rec.record(c.field(), 0.05, pose); },
                "ContactCommandRecorder::record: time must advance, got 0.05 s after 0.05 s");
  expectInvalid([&] { rec.record(c.field(), 0.1, da::Pose2(da::test::kNaN, 0.0, 0.0)); },
                "ContactCommandRecorder::record: footprint pose must be finite");
}

}  // namespace anomaly_score_test
