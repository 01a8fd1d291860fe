// mpi::Serializer's byte packing (mpi/serialize.hpp, no MPI needed): every record travels
// whole, each field with the value it had. Built with or without MPI, so the round trips are
// checked in the ordinary test build.
#include <deltaarray/mpi/serialize.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace serialize_test {

namespace da = deltaarray;
namespace dm = deltaarray::mpi;
using da::Vec2;
using da::Vec3;

template <typename T>
T roundTrip(const T& value, std::vector<unsigned char>* bytes = nullptr) {
  dm::ByteWriter w;
  w.put(value);
  dm::ByteReader r(w.buffer().data(), w.buffer().size());
  T back = r.get<T>();
  EXPECT_EQ(r.remaining(), 0u) << "bytes left after reading back";
  if (bytes) *bytes = w.buffer();
  return back;
}

template <typename T>
std::vector<unsigned char> bytesOf(const T& value) {
  dm::ByteWriter w;
  w.put(value);
  return w.buffer();
}

// Every field of a frame set, none to its default; activation weights as the footprint
// activation leaves them (one per delta, between 0 and 1).
da::FingertipFrame distinctFrame(double t) {
  da::FingertipFrame f = da::FingertipFrame::zero(3, t);
  f.positions << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9;
  f.forces = 2.0 * f.positions;
  f.normals = -f.positions;
  f.points = f.positions.array() + 1.0;
  f.depths << 1e-3, 0.0, std::sqrt(2.0) * 1e-4;
  f.activation.resize(3);
  f.activation << 1.0, 0.25, 0.0;
  return f;
}

da::ObjectSample distinctSample(double t) {
  da::ObjectSample s;
  s.t = t;
  s.position = Vec3(0.01, -0.02, 0.03 + t);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 + t, Vec3(1, 2, 3).normalized()));
  s.linearVelocity = Vec3(1, 2, 3);
  s.angularVelocity = Vec3(-4, 5, -6);
  s.linearAcceleration = Vec3(7, -8, 9);
  s.contacts = 11;
  s.normalForce = 0.5 + t;
  return s;
}

TEST(Serializer, AFingertipFrameTravelsWithItsActivationWeights) {
  const da::FingertipFrame f = distinctFrame(0.25);
  const da::FingertipFrame back = roundTrip(f);
  EXPECT_EQ(back.t, f.t);
  EXPECT_EQ(back.positions, f.positions);
  EXPECT_EQ(back.forces, f.forces);
  EXPECT_EQ(back.normals, f.normals);
  EXPECT_EQ(back.points, f.points);
  EXPECT_EQ(back.depths, f.depths);
  ASSERT_EQ(back.activation.size(), 3);  // the field mpi once dropped
  EXPECT_EQ(back.activation, f.activation);
  EXPECT_TRUE(back.parked(2) && !back.parked(0));
}

TEST(Serializer, AnObjectSampleAndAGaitEpisodeTravelWhole) {
  const da::ObjectSample s = distinctSample(0.5);
  const da::ObjectSample sb = roundTrip(s);
  EXPECT_EQ(sb.t, s.t);
  EXPECT_EQ(sb.position, s.position);
  EXPECT_EQ(sb.orientation.coeffs(), s.orientation.coeffs());
  EXPECT_EQ(sb.linearVelocity, s.linearVelocity);
  EXPECT_EQ(sb.angularVelocity, s.angularVelocity);
  EXPECT_EQ(sb.linearAcceleration, s.linearAcceleration);
  EXPECT_EQ(sb.contacts, s.contacts);
  EXPECT_EQ(sb.normalForce, s.normalForce);

  da::GaitEpisode e;
  e.status = da::RolloutStatus::kTipped;
  e.refused = true;
  e.message = "too fast";
  e.measured = true;
  e.speed = 0.01;
  e.vertical = 0.002;
  e.accel = 3.5;
  e.flight = 0.125;
  const da::GaitEpisode eb = roundTrip(e);
  EXPECT_EQ(eb.status, e.status);
  EXPECT_EQ(eb.refused, e.refused);
  EXPECT_EQ(eb.message, e.message);
  EXPECT_EQ(eb.measured, e.measured);
  EXPECT_EQ(eb.speed, e.speed);
  EXPECT_EQ(eb.vertical, e.vertical);
  EXPECT_EQ(eb.accel, e.accel);
  EXPECT_EQ(eb.flight, e.flight);
}

TEST(Serializer, ATranslationOutcomeTravelsWithItsRecordAndError) {
  da::TranslationOutcome o;
  o.ran = true;
  o.status = da::RolloutStatus::kLeftArray;
  o.skipReason = "none";
  o.final = Vec2(0.01, 0.02);
  o.finalYaw = -0.5;
  o.path = {Vec2(0, 0), Vec2(0.01, 0.02)};
  o.headings = {0.0, -0.5};
  o.times = {0.0, 0.05};
  o.yieldedSteps = 17;
  o.message = "left the array at tick 1";
  o.trajectory.push_back(distinctSample(0.0));
  o.trajectory.push_back(distinctSample(0.05));
  o.fingertips = {distinctFrame(0.0), distinctFrame(0.05)};
  o.error = "runTranslations: job 3 of 8 threw: boom";
  std::vector<unsigned char> bytes;
  const da::TranslationOutcome b = roundTrip(o, &bytes);
  EXPECT_EQ(b.ran, o.ran);
  EXPECT_EQ(b.status, o.status);
  EXPECT_EQ(b.skipReason, o.skipReason);
  EXPECT_EQ(b.final, o.final);
  EXPECT_EQ(b.finalYaw, o.finalYaw);
  EXPECT_EQ(b.path, o.path);
  EXPECT_EQ(b.headings, o.headings);
  EXPECT_EQ(b.times, o.times);
  EXPECT_EQ(b.yieldedSteps, o.yieldedSteps);
  EXPECT_EQ(b.message, o.message);
  ASSERT_EQ(b.trajectory.size(), 2u);
  EXPECT_EQ(b.trajectory[1].position, o.trajectory[1].position);
  ASSERT_EQ(b.fingertips.size(), 2u);
  EXPECT_EQ(b.fingertips[1].activation, o.fingertips[1].activation);
  EXPECT_EQ(b.error, o.error);
  EXPECT_TRUE(b.failed());
  // Written again, the copy gives the same bytes: nothing was lost or reordered.
  EXPECT_EQ(bytesOf(b), bytes);
}

// The guard every record's static_assert uses: a member the list forgets, or one it names
// twice, is refused at compile time.
struct ListedRecord {
  double t = 0.0;
  Eigen::VectorXd v;
  std::string s;
  static constexpr auto fields() {
    return std::make_tuple(da::field("t", &ListedRecord::t), da::field("v", &ListedRecord::v),
                           da::field("s", &ListedRecord::s));
  }
};
struct ForgottenMember {
  double t = 0.0;
  Eigen::VectorXd v;
  Eigen::VectorXd added;  // not in fields()
  static constexpr auto fields() {
    return std::make_tuple(da::field("t", &ForgottenMember::t),
                           da::field("v", &ForgottenMember::v));
  }
};
struct MemberNamedTwice {
  double t = 0.0;
  double u = 0.0;
  static constexpr auto fields() {
    return std::make_tuple(da::field("t", &MemberNamedTwice::t),
                           da::field("t", &MemberNamedTwice::t));
  }
};
static_assert(da::listsEveryField<ListedRecord>());
static_assert(!da::listsEveryField<ForgottenMember>());
static_assert(!da::listsEveryField<MemberNamedTwice>());
static_assert(da::listsEveryField<da::FingertipFrame>() &&
              da::listsEveryField<da::ObjectSample>() &&
              da::listsEveryField<da::TranslationOutcome>() &&
              da::listsEveryField<da::GaitEpisode>());

TEST(Serializer, AUsersRecordThatListsItsFieldsIsSerialisable) {
  ListedRecord r;
  r.t = 1.5;
  r.v = Eigen::VectorXd::LinSpaced(4, -1.0, 1.0);
  r.s = "abc";
  const ListedRecord b = roundTrip(r);
  EXPECT_EQ(b.t, r.t);
  EXPECT_EQ(b.v, r.v);
  EXPECT_EQ(b.s, r.s);
  std::vector<std::string> names;
  da::forEachField(r, [&](const char* name, const auto&) { names.emplace_back(name); });
  EXPECT_EQ(names, (std::vector<std::string>{"t", "v", "s"}));
}

}  // namespace serialize_test
