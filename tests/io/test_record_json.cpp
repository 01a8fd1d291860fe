// io/record_json.hpp: every record as JSON from its field list, read back field by field;
// core/fields.hpp's fieldsAre(), the guard of the encoders that write a derived view; and the
// trajectory CSV (sim/object_trajectory.hpp), checked against the field list it must follow.
#include <deltaarray/core/fields.hpp>
#include <deltaarray/io/csv.hpp>
#include <deltaarray/io/json.hpp>
#include <deltaarray/io/record_json.hpp>
#include <deltaarray/tasks/evaluation.hpp>
#include <deltaarray/tasks/gait_episode.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "test_support.hpp"

namespace record_json_test {

namespace da = deltaarray;
using da::Vec2;
using da::Vec3;

// Whether two values are the same bits (numbers: == and the same sign, NaN equal to NaN),
// member by member for records: what a reader must give back.
bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return a == b && std::signbit(a) == std::signbit(b);
}
template <typename T>
bool same(const T& a, const T& b);

template <typename Record, std::size_t... I>
bool sameFields(const Record& a, const Record& b, std::index_sequence<I...>) {
  const auto fs = Record::fields();
  return (same(a.*(std::get<I>(fs).member), b.*(std::get<I>(fs).member)) && ...);
}

template <typename T>
bool same(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, Eigen::Quaterniond>) {
    return same(a.coeffs(), b.coeffs());
  } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
    if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index c = 0; c < a.cols(); ++c)
        if (!same(double(a(i, c)), double(b(i, c)))) return false;
    return true;
  } else if constexpr (std::is_same_v<T, da::ObjectTrajectory>) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!same(a[k], b[k])) return false;
    return true;
  } else if constexpr (da::detail::is_std_vector<T>::value) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!same(a[k], b[k])) return false;
    return true;
  } else if constexpr (da::has_fields_v<T>) {
    return sameFields(a, b, std::make_index_sequence<std::tuple_size_v<decltype(T::fields())>>{});
  } else {
    return a == b;  // bool, integers, enums, strings
  }
}

// Every field set, none to its default.
da::ObjectSample sampleAt(double t) {
  da::ObjectSample s;
  s.t = t;
  s.position = Vec3(0.01, -0.02, 0.03 + t);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 + t, Vec3(1, 2, 3).normalized()));
  s.linearVelocity = Vec3(1.0 / 3.0, 2, -0.0);
  s.angularVelocity = Vec3(-4, 5e-300, -6);
  s.linearAcceleration = Vec3(7, -8, 9e300);
  s.contacts = 11;
  s.normalForce = 0.5 + t;
  return s;
}

da::FingertipFrame frameAt(double t) {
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

da::GaitEpisode episode() {
  da::GaitEpisode e;
  e.status = da::RolloutStatus::kLeftArray;
  e.refused = true;
  e.message = "too fast";
  e.measured = true;
  e.speed = 0.25;
  e.vertical = 0.001;
  e.accel = 2;
  e.flight = 0.5;
  return e;
}

da::TranslationOutcome outcome() {
  da::TranslationOutcome o;
  o.ran = true;
  o.status = da::RolloutStatus::kTunnelled;
  o.skipReason = "none";
  o.final = Vec2(0.01, 0.02);
  o.finalYaw = -0.5;
  o.path = {Vec2(0, 0), Vec2(0.01, 0.02)};
  o.headings = {0.0, -0.5};
  o.times = {0.0, 0.05};
  o.yieldedSteps = 1L << 40;
  o.message = "tunnelled at tick 1: \"quoted\" <b>";
  o.trajectory.push_back(sampleAt(0.0));
  o.trajectory.push_back(sampleAt(0.05));
  o.fingertips = {frameAt(0.0), frameAt(0.05)};
  o.fingertips[1].forces.resize(0, 3);  // no contact: zero rows
  o.fingertips[1].activation.resize(0);
  o.error = "runTranslations: job 3 of 8 threw: boom (\u00e9)";
  return o;
}

template <typename Record>
Record roundTrip(const Record& r) {
  da::io::JsonWriter w;
  da::io::writeFields(w, r);
  Record back;
  da::io::readFields(da::io::Json::parse(w.str()), back);
  return back;
}

template <typename Record>
std::vector<std::string> keysOf(const Record& r) {
  std::vector<std::string> keys;
  const da::io::Json json = da::io::recordJson(r);
  for (const auto& member : json.members())
    keys.push_back(member.first);
  return keys;
}

TEST(RecordJson, EveryRecordReadsBackFieldByField) {
  const da::ObjectSample s = sampleAt(0.5);
  EXPECT_TRUE(same(roundTrip(s), s));
  const da::FingertipFrame f = frameAt(0.25);
  EXPECT_TRUE(same(roundTrip(f), f));
  const da::GaitEpisode e = episode();
  EXPECT_TRUE(same(roundTrip(e), e));
  const da::TranslationOutcome o = outcome();
  const da::TranslationOutcome back = roundTrip(o);
  EXPECT_TRUE(same(back, o));
  EXPECT_EQ(back.fingertips[1].forces.rows(), 0);
  EXPECT_EQ(back.fingertips[0].activation.size(), 3);  // the field mpi once dropped
  // The comparison itself sees a field that differs.
  da::TranslationOutcome changed = o;
  changed.fingertips[0].activation[1] = 0.5;
  EXPECT_FALSE(same(changed, o));
}

// The format's keys: the records' field names in their lists' order. A field added to a
// record changes them (and its JSON) with no change to io/record_json.hpp.
TEST(RecordJson, KeysAreTheFieldListsNamesInOrder) {
  EXPECT_EQ(
      keysOf(da::ObjectSample{}),
      (std::vector<std::string>{"t", "position", "orientation", "linearVelocity", "angularVelocity",
                                "linearAcceleration", "contacts", "normalForce"}));
  EXPECT_EQ(keysOf(da::FingertipFrame{}),
            (std::vector<std::string>{"t", "positions", "forces", "normals", "points", "depths",
                                      "activation"}));
  EXPECT_EQ(keysOf(da::GaitEpisode{}),
            (std::vector<std::string>{"status", "refused", "message", "measured", "speed",
                                      "vertical", "accel", "flight"}));
  EXPECT_EQ(keysOf(da::TranslationOutcome{}),
            (std::vector<std::string>{"ran", "status", "skipReason", "final", "finalYaw", "path",
                                      "headings", "times", "yieldedSteps", "message", "trajectory",
                                      "fingertips", "error"}));
}

TEST(RecordJson, EncodesEachTypeAsDocumented) {
  da::io::JsonWriter w;
  da::io::writeFields(w, episode());
  EXPECT_EQ(w.str(),
            R"({"status":"left_array","refused":true,"message":"too fast","measured":true,)"
            R"("speed":0.25,"vertical":0.001,"accel":2,"flight":0.5})");
  da::ObjectSample s;
  s.orientation = Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5);  // w, x, y, z
  s.normalForce = da::test::kInf;                            // not a record's value: null
  const da::io::Json j = da::io::recordJson(s);
  EXPECT_EQ(j.at("orientation").at(0).number(), 0.5);  // w first
  EXPECT_EQ(j.at("orientation").at(1).number(), -0.5);
  EXPECT_EQ(j.at("position").size(), 3u);
  EXPECT_EQ(j.at("normalForce").type(), da::io::Json::Type::kNull);
  da::ObjectSample back;
  da::io::readFields(j, back);
  EXPECT_TRUE(std::isnan(back.normalForce));
  const da::io::Json frame = da::io::recordJson(frameAt(0.0));
  ASSERT_EQ(frame.at("positions").size(), 3u);  // rows, each x, y, z
  EXPECT_EQ(frame.at("positions").at(1).at(2).number(), 0.6);
  EXPECT_EQ(da::io::recordJson(da::FingertipFrame{}).at("positions").size(), 0u);
  const da::io::Json o = da::io::recordJson(outcome());
  EXPECT_EQ(o.at("yieldedSteps").integer(), 1LL << 40);  // exact
  EXPECT_EQ(o.at("trajectory").size(), 2u);
  EXPECT_EQ(o.at("trajectory").at(1).at("t").number(), 0.05);
}

// A GaitEpisode is flat: its JSON is a row of io::recordsCsv, a table with one column per field.
TEST(RecordJson, AFlatRecordIsACsvRow) {
  da::io::Json rows = da::io::Json::array();
  rows.push(da::io::recordJson(episode()));
  EXPECT_EQ(da::io::recordsCsv(rows).substr(0, 55),
            "status,refused,message,measured,speed,vertical,accel,fl");
}

TEST(RecordJson, RefusesTextThatIsNotTheRecord) {
  const da::io::Json good = da::io::recordJson(outcome());
  auto read = [](const std::string& text) {
    da::TranslationOutcome o;
    da::io::readFields(da::io::Json::parse(text), o, "test");
  };
  std::string text = good.dump();
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  da::test::expectInvalid([&] { read(edited("\"ran\": true", "\"ran\": 1")); },
                          "test: ran: expected a boolean, got a number");
  da::test::expectInvalid([&] { read(edited("\"ran\": true", "\"rn\": true")); },
                          "test: the record: expected a member 'ran', got none");
  da::test::expectInvalid([&] { read(edited("\"ran\": true", "\"ran\": true, \"extra\": 1")); },
                          "test: the record: expected only the record's fields, got a member "
                          "'extra'");
  da::test::expectInvalid([&] { read(edited("\"ran\": true", "\"ran\": true, \"ran\": true")); },
                          "test: the record: expected 13 members, got 14");
  da::test::expectInvalid([&] { read(edited("\"tunnelled\"", "\"sideways\"")); },
                          "test: status: expected an enumerator's name (toString), got 'sideways'");
  da::test::expectInvalid([&] { read(edited("1099511627776", "0.5")); },
                          "test: yieldedSteps: expected an integer in");
  da::test::expectInvalid([&] { read(edited("\"contacts\": 11", "\"contacts\": 1e10")); },
                          "test: trajectory[0].contacts: expected an integer in");
  // A trajectory read back is checked as a rollout's: its times must increase.
  da::test::expectInvalid([&] { read(edited("\"t\": 0.05", "\"t\": 0")); },
                          "ObjectTrajectory::push_back: times must increase");
  da::ObjectSample s;
  da::io::Json sample = da::io::recordJson(s);
  sample["orientation"] = std::vector<double>{1, 0, 0};
  da::test::expectInvalid([&] { da::io::readFields(sample, s, "test"); },
                          "test: orientation: expected 4 numbers [w, x, y, z], got 3");
  sample = da::io::recordJson(s);
  sample["position"] = std::vector<double>{1, 0};
  da::test::expectInvalid([&] { da::io::readFields(sample, s, "test"); },
                          "test: position: expected 3 numbers, got 2");
  da::FingertipFrame f;
  da::io::Json frame = da::io::recordJson(frameAt(0.0));
  frame["forces"] = da::io::Json::array();
  frame["forces"].push(std::vector<double>{1, 2});
  da::test::expectInvalid([&] { da::io::readFields(frame, f, "test"); },
                          "test: forces[0]: expected a row of 3 numbers, got 2");
}

// The guard of a derived view's encoder: true for the record's names in order, false for a
// missing, extra, renamed or reordered one.
static_assert(da::fieldsAre<da::GaitEpisode>("status", "refused", "message", "measured", "speed",
                                             "vertical", "accel", "flight"));
static_assert(!da::fieldsAre<da::GaitEpisode>("status", "refused", "message", "measured", "speed",
                                              "vertical", "accel"));
static_assert(!da::fieldsAre<da::GaitEpisode>("status", "refused", "message", "measured", "speed",
                                              "vertical", "accel", "flight", "extra"));
static_assert(!da::fieldsAre<da::GaitEpisode>("status", "refused", "message", "measured", "speed",
                                              "vertical", "accel", "flights"));
static_assert(!da::fieldsAre<da::GaitEpisode>("refused", "status", "message", "measured", "speed",
                                              "vertical", "accel", "flight"));

// Each field's numbers, flattened in the list's order (a quaternion w, x, y, z).
std::vector<double> flatten(const da::ObjectSample& s) {
  std::vector<double> v;
  da::forEachField(s, [&](const char*, const auto& member) {
    using M = std::decay_t<decltype(member)>;
    if constexpr (std::is_same_v<M, Eigen::Quaterniond>) {
      v.insert(v.end(), {member.w(), member.x(), member.y(), member.z()});
    } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<M>, M>) {
      for (Eigen::Index i = 0; i < member.size(); ++i)
        v.push_back(member[i]);
    } else {
      v.push_back(static_cast<double>(member));
    }
  });
  return v;
}

// ObjectTrajectory::writeCsv names ObjectSample's members by hand (x, y, z, qw, ...): its
// columns must be every field's numbers in the list's order, so a field added to the record
// and not to the CSV fails here.
TEST(RecordJson, TheTrajectoryCsvHoldsEveryFieldInTheListsOrder) {
  da::ObjectSample s;
  s.t = 0.125;
  s.position = Vec3(1, 2, 3);
  s.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  s.linearVelocity = Vec3(4, 5, 6);
  s.angularVelocity = Vec3(7, 8, 9);
  s.linearAcceleration = Vec3(10, 11, 12);
  s.contacts = 13;
  s.normalForce = 14.5;  // every value exact in 10 digits (writeCsv's precision)
  da::ObjectTrajectory trajectory;
  trajectory.push_back(s);
  std::ostringstream os;
  trajectory.writeCsv(os);
  std::istringstream in(os.str());
  std::string header;
  std::string row;
  std::getline(in, header);
  std::getline(in, row);
  std::vector<double> columns;
  std::istringstream cells(row);
  for (std::string cell; std::getline(cells, cell, ',');)
    columns.push_back(std::stod(cell));
  EXPECT_EQ(da::test::countOf(header, ",") + 1, flatten(s).size()) << header;
  EXPECT_EQ(columns, flatten(s));
}

}  // namespace record_json_test
