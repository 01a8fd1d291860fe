// io/replay.hpp: the data a replay page embeds decodes to the record, the page is
// self-contained and small, and bad records or paths are refused before any file is written.
// (The page itself runs in a real browser in tests/io/browser/.)
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/io/json.hpp>
#include <deltaarray/io/replay.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "replay_fixture.hpp"
#include "test_support.hpp"

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace replay_test {

namespace da = deltaarray;
namespace fs = std::filesystem;
using da::io::Json;

// A fresh empty folder under the system's temporary one, removed at the end of the test.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("deltaarray-replay-" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path), {}));
  }
};

std::string readFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<double> numbers(const Json& array) {
  std::vector<double> v;
  for (const Json& x : array.items())
    v.push_back(x.number());
  return v;
}

TEST(ReplayData, DecodesToTheRecord) {
  const da::test::ReplayCase c = da::test::syntheticReplay(60);
  const Json d = Json::parse(da::io::replayData(c.scene, c.trajectory, c.fingertips));
  const std::size_t n = c.scene.centres.size(), frames = c.trajectory.size();
  EXPECT_EQ(d.at("format").string(), "deltaarray-replay");
  EXPECT_EQ(d.at("deltas").number(), 64.0);
  EXPECT_EQ(d.at("frames").number(), 61.0);
  const Json& u = d.at("units");
  const double length = u.at("length").number(), pose = u.at("pose").number();
  const double quat = u.at("quaternion").number(), time = u.at("time").number();

  const std::vector<double> centres = numbers(d.at("centres"));
  ASSERT_EQ(centres.size(), 2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(centres[2 * i] * length, c.scene.centres[i].x(), 0.5 * length + 1e-12);
    EXPECT_NEAR(centres[2 * i + 1] * length, c.scene.centres[i].y(), 0.5 * length + 1e-12);
  }
  // Times and poses, sample by sample; fingertips summed over the frames' differences.
  const std::vector<double> t = numbers(d.at("t")), p = numbers(d.at("pose"));
  const std::vector<double> tips = numbers(d.at("tips"));
  ASSERT_EQ(t.size(), frames);
  ASSERT_EQ(p.size(), 7 * frames);
  ASSERT_EQ(tips.size(), 3 * n * frames);
  std::vector<double> acc(3 * n, 0.0);
  double tk = 0.0;
  for (std::size_t k = 0; k < frames; ++k) {
    const da::ObjectSample& s = c.trajectory[k];
    tk += t[k];
    EXPECT_NEAR(tk * time, s.t, 1e-9);
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(p[7 * k + static_cast<std::size_t>(j)] * pose, s.position[j], 0.5 * pose + 1e-12);
    const Eigen::Quaterniond q(p[7 * k + 3] * quat, p[7 * k + 4] * quat, p[7 * k + 5] * quat,
                               p[7 * k + 6] * quat);
    EXPECT_LT(q.angularDistance(s.orientation), 1e-5) << "sample " << k;
    const da::FingertipFrame& f = c.fingertips[k];
    const std::string hex = d.at("contacts").at(k).string();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        acc[3 * i + j] += tips[3 * n * k + 3 * i + j];
        const double centre = j == 0 ? centres[2 * i] : j == 1 ? centres[2 * i + 1] : 0.0;
        EXPECT_NEAR((acc[3 * i + j] + centre) * length,
                    f.positions(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)), length)
            << "fingertip " << i << " at sample " << k;
      }
      const int nibble = std::stoi(hex.substr(i / 4, 1), nullptr, 16);
      EXPECT_EQ(((nibble >> (i % 4)) & 1) == 1, f.touching(static_cast<int>(i)))
          << "contact of fingertip " << i << " at sample " << k;
    }
  }
  // The scene: walls, parked and faulty deltas by index, the task and the outcome.
  EXPECT_EQ(numbers(d.at("walls")), (std::vector<double>{62, 63}));
  EXPECT_EQ(numbers(d.at("parked")), (std::vector<double>{1}));
  // Every fault kind of the table, in its order, with its deltas and how the page shows it.
  ASSERT_EQ(d.at("faults").size(), std::size(da::kFaultKinds));
  const std::vector<double> faulty[] = {{1}, {7}, {8}};  // dead, stuck, weak
  for (std::size_t k = 0; k < std::size(da::kFaultKinds); ++k) {
    const Json& kind = d.at("faults").at(k);
    EXPECT_EQ(kind.at("name").string(), da::kFaultKinds[k].name);
    EXPECT_EQ(kind.at("colour").string(), da::kFaultKinds[k].colour);
    EXPECT_EQ(kind.at("mark").string(), da::kFaultKinds[k].mark);
    EXPECT_EQ(kind.at("meaning").string(), da::kFaultKinds[k].meaning);
    EXPECT_EQ(numbers(kind.at("deltas")), faulty[k]) << da::kFaultKinds[k].name;
  }
  EXPECT_EQ(d.at("phases").number(), 2.0);
  EXPECT_EQ(d.at("cells").size(), n);
  EXPECT_EQ(d.at("cells").at(0).size(), 12u);  // a hexagon's six vertices
  const std::vector<double> goal = numbers(d.at("goal"));
  EXPECT_NEAR(goal[0], c.scene.goal->x, 1e-8);
  EXPECT_NEAR(goal[2], c.scene.goal->yaw, 1e-8);
  const std::vector<double> start = numbers(d.at("start"));  // unset: the first sample
  EXPECT_NEAR(start[0], c.trajectory.front().position.x(), 1e-8);
  EXPECT_NEAR(start[2], c.trajectory.front().heading(), 1e-8);
  EXPECT_TRUE(d.at("goalHeading").boolean());
  EXPECT_EQ(d.at("status").string(), "ok");
  EXPECT_NEAR(d.at("finalError").number(), *c.scene.finalError, 1e-9);
  EXPECT_EQ(d.at("field").size(), 1u);
  EXPECT_EQ(d.at("object").at("shape").string(), "cuboid");
  EXPECT_NEAR(d.at("object").at("sizeY").number(), 0.05, 1e-12);
}

// The object's outline, which the page draws every shape from: the body-frame vertices of the
// shape exactly (not quantised), in order: a polygon's (a star, 10 vertices, not convex), a
// cuboid's corners, a disk's 48-gon; its shape named.
TEST(ReplayData, WritesTheObjectsOutlineFromItsVertices) {
  auto written = [](const da::ObjectSpec& object) {
    const da::test::ReplayCase c = da::test::syntheticReplay(5, 0.05, false, true, object);
    return Json::parse(da::io::replayData(c.scene, c.trajectory, c.fingertips)).at("object");
  };
  const std::vector<std::pair<da::ObjectSpec, std::string>> objects = {
      {da::ObjectSpec::shaped(da::benchmarkShape("star")), "polygon"},
      {da::ObjectSpec::shaped(da::benchmarkShape("cross")), "polygon"},
      {da::ObjectSpec::cuboid(0.09, 0.05, 0.01, 0.1), "cuboid"},
      {da::ObjectSpec::disk(0.03, 0.01, 0.1), "disk"}};
  for (const auto& [object, name] : objects) {
    const Json o = written(object);
    EXPECT_EQ(o.at("shape").string(), name);
    const std::vector<da::Vec2> want = object.footprintOutline(da::Vec2::Zero(), 0.0);
    ASSERT_EQ(o.at("outline").size(), want.size()) << name;
    for (std::size_t k = 0; k < want.size(); ++k)
      EXPECT_EQ(numbers(o.at("outline").at(k)), (std::vector<double>{want[k].x(), want[k].y()}))
          << name << " vertex " << k;
  }
  // The star's are its PlanarShape's own vertices (body frame at the centroid), in order.
  const da::PlanarShape star = da::benchmarkShape("star");
  const Json o = written(da::ObjectSpec::shaped(star));
  ASSERT_EQ(o.at("outline").size(), 10u);
  for (Eigen::Index k = 0; k < star.vertices().cols(); ++k) {
    const Json& v = o.at("outline").at(static_cast<std::size_t>(k));
    EXPECT_EQ(v.at(0).number(), star.vertices()(0, k)) << "vertex " << k;
    EXPECT_EQ(v.at(1).number(), star.vertices()(1, k)) << "vertex " << k;
  }
}

// Footprint activation: per frame, the deltas whose weight is below 1/2, as the contacts; a
// record without weights has none at all.
TEST(ReplayData, DeltasParkedByFootprintActivationPerFrame) {
  const da::test::ReplayCase c = da::test::syntheticReplay(60, 0.05, false, true);
  const Json d = Json::parse(da::io::replayData(c.scene, c.trajectory, c.fingertips));
  const std::size_t n = c.scene.centres.size();
  ASSERT_EQ(d.at("asleep").size(), c.trajectory.size());
  std::size_t parked = 0, changed = 0;
  for (std::size_t k = 0; k < c.trajectory.size(); ++k) {
    const std::string hex = d.at("asleep").at(k).string();
    const da::FingertipFrame& f = c.fingertips[k];
    for (std::size_t i = 0; i < n; ++i) {
      const int nibble = std::stoi(hex.substr(i / 4, 1), nullptr, 16);
      const bool asleep = ((nibble >> (i % 4)) & 1) == 1;
      EXPECT_EQ(asleep, f.activation[static_cast<Eigen::Index>(i)] < 0.5)
          << "delta " << i << " at sample " << k;
      parked += asleep;
      if (k > 0) changed += asleep != c.fingertips[k - 1].parked(static_cast<int>(i));
    }
  }
  EXPECT_GT(parked, 20 * c.trajectory.size());  // most of the array sleeps under a small plate
  EXPECT_GT(changed, 0u);                       // and wakes and sleeps as it moves
  const da::test::ReplayCase plain = da::test::syntheticReplay(5);
  EXPECT_EQ(Json::parse(da::io::replayData(plain.scene, plain.trajectory, plain.fingertips))
                .at("asleep")
                .size(),
            0u);
}

TEST(ReplayData, FieldFramesEveryTickAndAnUnsetOutcome) {
  da::test::ReplayCase c = da::test::syntheticReplay(10, 0.05, true);
  c.scene.finalError.reset();
  c.scene.finalHeadingError.reset();
  c.scene.goal.reset();
  const Json d = Json::parse(da::io::replayData(c.scene, c.trajectory, c.fingertips));
  ASSERT_EQ(d.at("field").size(), 11u);
  EXPECT_EQ(d.at("field").at(3).size(), 128u);
  // The attractor points at its goal from every delta: the first delta's arrow agrees.
  // Frames are differences from the previous one: summed, every arrow of every frame.
  const double speed = d.at("units").at("speed").number();
  std::vector<double> acc(128, 0.0);
  for (std::size_t k = 0; k < 11; ++k)
    for (std::size_t j = 0; j < 128; ++j) {
      acc[j] += d.at("field").at(k).at(j).number();
      EXPECT_NEAR(acc[j] * speed, c.scene.fieldFrames[k][j / 2][static_cast<Eigen::Index>(j % 2)],
                  0.5 * speed + 1e-12)
          << "frame " << k << ", delta " << j / 2;
    }
  EXPECT_GT(c.scene.fieldFrames[3][0].norm(), 0.01);                // real arrows, not zeros
  EXPECT_NE(c.scene.fieldFrames[3][0], c.scene.fieldFrames[4][0]);  // that change
  EXPECT_EQ(d.at("goal").type(), Json::Type::kNull);
  EXPECT_EQ(d.at("finalError").type(), Json::Type::kNull);
}

TEST(ReplayHtml, SelfContainedAndItsTitleEscaped) {
  da::test::ReplayCase c = da::test::syntheticReplay(20);
  c.scene.title = "a </script><b>title</b> & \"more\"";
  const std::string html = da::io::replayHtml(c.scene, c.trajectory, c.fingertips);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // Nothing is fetched: no URL, no external script, style, image or font.
  for (const char* outside : {"http:", "https:", "src=", "<link", "@import", "url(", "<img"})
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  // The title cannot end a script or open an element: three script elements, one <b> (none).
  EXPECT_EQ(da::test::countOf(html, "</script>"), 3u);
  EXPECT_EQ(da::test::countOf(html, "<b>"), 0u);
  EXPECT_NE(html.find("<title>a &lt;/script&gt;&lt;b&gt;title&lt;/b&gt; &amp; &quot;more&quot;"),
            std::string::npos);
  EXPECT_NE(html.find("window.replay = {"), std::string::npos);
}

// The size goal: an 8x8 rollout of 400 ticks well under 2 MB, also with the field recorded
// every tick (a closed loop's). (Measured: docs/design.md, "Replays".)
TEST(ReplayHtml, An8x8RolloutOf400TicksIsWellUnder2MB) {
  for (bool fieldEveryTick : {false, true}) {
    const da::test::ReplayCase c = da::test::syntheticReplay(400, 0.05, fieldEveryTick);
    const std::string html = da::io::replayHtml(c.scene, c.trajectory, c.fingertips);
    std::printf("replay of an 8x8 array over 400 ticks, field %s: %zu bytes (%.3f MiB)\n",
                fieldEveryTick ? "every tick" : "fixed", html.size(),
                static_cast<double>(html.size()) / (1024.0 * 1024.0));
    RecordProperty(fieldEveryTick ? "bytes_field_every_tick" : "bytes",
                   static_cast<int>(html.size()));
    EXPECT_LT(html.size(), 2u * 1024u * 1024u);
    EXPECT_LT(html.size(), 1024u * 1024u);  // the encoding's own budget
  }
}

TEST(WriteReplay, WritesThePageAndReplacesAnOldOne) {
  const TempDir dir("write");
  const da::test::ReplayCase c = da::test::syntheticReplay(12);
  const fs::path file = dir.path / "replay.html";
  {
    std::ofstream old(file);
    old << "old";
  }
  da::io::writeReplay(file.string(), c.scene, c.trajectory, c.fingertips);
  EXPECT_EQ(readFile(file), da::io::replayHtml(c.scene, c.trajectory, c.fingertips));
  EXPECT_EQ(dir.entries(), 1u);  // no temporary file left beside it
}

// Every bad record throws invalid_argument naming writeReplay and the value, and leaves the
// folder as it was: no page, no temporary file.
TEST(WriteReplay, BadRecordsAreRefusedBeforeAnyFileIsWritten) {
  const TempDir dir("bad");
  const std::string file = (dir.path / "replay.html").string();
  const da::test::ReplayCase good = da::test::syntheticReplay(8);
  auto refused = [&](const std::string& needle, auto&& spoil) {
    da::test::ReplayCase c = good;
    spoil(c);
    da::test::expectInvalid([&] { da::io::writeReplay(file, c.scene, c.trajectory, c.fingertips); },
                            needle);
    EXPECT_EQ(dir.entries(), 0u) << "after: " << needle;
  };
  using C = da::test::ReplayCase;
  refused("writeReplay: fingertip 5 of frame 3 (t = 0.15 s) must be finite",
          [](C& c) { c.fingertips[3].positions(5, 2) = da::test::kNaN; });
  refused("writeReplay: scene.goal must be a finite pose within 1000 m, got (nan",
          [](C& c) { c.scene.goal->x = da::test::kNaN; });
  refused("writeReplay: scene.start must be a finite pose",
          [](C& c) { c.scene.start = da::Pose2(0.1, 0.1, da::test::kInf); });
  refused(
      "writeReplay: fingertip frame 2 must have 64 fingertips (one per delta: positions 64 x "
      "3, depths 64), got positions 63 x 3, depths 64",
      [](C& c) { c.fingertips[2].positions.conservativeResize(63, 3); });
  refused("writeReplay: expected one fingertip frame per trajectory sample (9), got 8",
          [](C& c) { c.fingertips.pop_back(); });
  refused("got 0 (hint: RolloutRequest::recordFingertips)", [](C& c) { c.fingertips.clear(); });
  refused(
      "writeReplay: expected a record of at least one tick (2 samples: the start and a tick), "
      "got 1 sample (zero ticks)",
      [](C& c) {
        da::ObjectTrajectory one;
        one.push_back(c.trajectory.front());
        c.trajectory = one;
        c.fingertips.resize(1);
      });
  refused("got 0 samples", [](C& c) { c.trajectory.clear(); });
  refused("writeReplay: fingertip frame 4 must be at its sample's time 0.2 s, got 0.25 s",
          [](C& c) { c.fingertips[4].t = 0.25; });
  refused("writeReplay: depth of fingertip 0 of frame 1 must be finite, got inf",
          [](C& c) { c.fingertips[1].depths[0] = da::test::kInf; });
  refused("writeReplay: fingertip 9 of frame 0 (t = 0 s) must be finite, within 1000 m, got (1e+06",
          [](C& c) { c.fingertips[0].positions(9, 0) = 1e6; });
  refused("writeReplay: trajectory sample 0 must have a unit quaternion, got norm 2", [](C& c) {
    da::ObjectTrajectory t;
    for (da::ObjectSample s : c.trajectory) {
      if (t.empty()) s.orientation.coeffs() *= 2.0;
      t.push_back(s);
    }
    c.trajectory = t;
  });
  refused("writeReplay: scene.fieldFrames must hold no frame, one, or one per sample (9), got 2",
          [](C& c) { c.scene.fieldFrames.push_back(c.scene.fieldFrames[0]); });
  refused("writeReplay: scene.fieldFrames[0][3] (m/s) must be finite, got (nan",
          [](C& c) { c.scene.fieldFrames[0][3].x() = da::test::kNaN; });
  refused("writeReplay: scene.groups[4] must be in [0, 2), got 2",
          [](C& c) { c.scene.groups[4] = 2; });
  refused("writeReplay: scene.walls must have one entry per delta (64) or none, got 3",
          [](C& c) { c.scene.walls.resize(3); });
  refused("writeReplay: expected at least one delta (scene.centres), got none",
          [](C& c) { c.scene.centres.clear(); });
  refused("writeReplay: scene.spacing (m) must be finite and > 0, got 0",
          [](C& c) { c.scene.spacing = 0.0; });
  refused("writeReplay: scene.finalError (m) must be finite and >= 0 (or unset), got nan",
          [](C& c) { c.scene.finalError = da::test::kNaN; });
  refused("writeReplay: scene.object: ObjectSpec: sizeX (m) must be finite and > 0, got -1",
          [](C& c) { c.scene.object.sizeX = -1.0; });
  refused("writeReplay: scene.cells[2] must have at least 3 vertices, got 2",
          [](C& c) { c.scene.cells[2].resize(2); });
  refused(
      "writeReplay: fingertip frame 1 must have no activation weight or one per delta (64), "
      "got 3",
      [](C& c) { c.fingertips[1].activation.setOnes(3); });
  refused("writeReplay: activation weight of delta 2 of frame 0 must be finite, got nan", [](C& c) {
    c.fingertips[0].activation.setOnes(64);
    c.fingertips[0].activation[2] = da::test::kNaN;
  });
}

TEST(WriteReplay, AnUnwritablePathThrowsAndLeavesNoFile) {
  const TempDir dir("unwritable");
  const da::test::ReplayCase c = da::test::syntheticReplay(5);
  auto refused = [&](const fs::path& file, const std::string& reason) {
    try {
      da::io::writeReplay(file.string(), c.scene, c.trajectory, c.fingertips);
      ADD_FAILURE() << "expected std::runtime_error for " << file;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("writeReplay: cannot write " + file.string() + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  };
  refused(dir.path / "missing" / "replay.html", "No such file or directory");
  {
    std::ofstream plain(dir.path / "plain");
    plain << "a file";
  }
  refused(dir.path / "plain" / "replay.html", "Not a directory");
  refused(dir.path, "it is a directory");
  EXPECT_EQ(dir.entries(), 1u);  // only "plain": no page and no temporary file
}

// The page's record is written by io/json's JsonWriter: a title that is not UTF-8 is refused
// before any file is written (a JSON text cannot hold it), as every bad record is.
TEST(WriteReplay, ATitleThatIsNotUtf8IsRefused) {
  const TempDir dir("utf8");
  da::test::ReplayCase c = da::test::syntheticReplay(4);
  c.scene.title = "caf\xe9";  // Latin-1
  da::test::expectInvalid(
      [&] {
        da::io::writeReplay((dir.path / "r.html").string(), c.scene, c.trajectory, c.fingertips);
      },
      "replayData: strings must be valid UTF-8, got byte 0xe9 at offset 3");
  EXPECT_EQ(dir.entries(), 0u);
}

// ---- several parts ---------------------------------------------------------------------------

// Three parts on the synthetic record: part 0 its cuboid, parts 1 and 2 a star and a disk on
// copies of its trajectory shifted and turned, each with a goal and a planned path.
std::vector<da::io::ReplayPart> threeParts(const da::test::ReplayCase& c) {
  std::vector<da::io::ReplayPart> parts(3);
  const da::ObjectSpec shapes[] = {c.scene.object,
                                   da::ObjectSpec::shaped(da::benchmarkShape("star")),
                                   da::ObjectSpec::disk(0.02, 0.01, 0.1)};
  const char* labels[] = {"0 cuboid", "1 star", "2 <disk> & co"};
  for (std::size_t k = 0; k < 3; ++k) {
    da::io::ReplayPart& p = parts[k];
    p.label = labels[k];
    p.object = shapes[k];
    const da::Vec3 shift(-0.05 * static_cast<double>(k), 0.04 * static_cast<double>(k), 0.0);
    for (da::ObjectSample s : c.trajectory) {
      s.position += shift;
      s.orientation =
          Eigen::AngleAxisd(0.2 * static_cast<double>(k), da::Vec3::UnitZ()) * s.orientation;
      p.trajectory.push_back(s);
    }
    const da::ObjectSample& last = p.trajectory.back();
    p.goal =
        da::Pose2(last.position.head<2>() + da::Vec2(0.001, 0.0), 0.1 * static_cast<double>(k));
    p.planned = {p.trajectory.front().position.head<2>(),
                 da::Vec2(0.1, 0.05 * static_cast<double>(k)), p.goal->position()};
  }
  return parts;
}

// The data holds every part: its label, its own outline, its goal, its planned path and (after
// part 0, the page's object) its poses, each decoding to what went in.
TEST(ReplayParts, TheDataHoldsEveryPartsLabelOutlineGoalPathAndPoses) {
  const da::test::ReplayCase c = da::test::syntheticReplay(30);
  const std::vector<da::io::ReplayPart> parts = threeParts(c);
  const Json d = Json::parse(da::io::replayData(c.scene, parts, c.fingertips));
  const double pose = d.at("units").at("pose").number(),
               quat = d.at("units").at("quaternion").number();
  ASSERT_EQ(d.at("parts").size(), parts.size());
  // Part 0 is the page's object: its outline and poses; the start its first sample, no goal
  // (the overlay draws every part's).
  EXPECT_EQ(d.at("object").at("outline").size(),
            parts[0].object.footprintOutline(da::Vec2::Zero(), 0.0).size());
  EXPECT_EQ(d.at("goal").type(), Json::Type::kNull);
  EXPECT_NEAR(d.at("start").at(0).number(), c.trajectory.front().position.x(), 1e-12);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Json& p = d.at("parts").at(k);
    EXPECT_EQ(p.at("label").string(), parts[k].label);
    const std::vector<da::Vec2> outline = parts[k].object.footprintOutline(da::Vec2::Zero(), 0.0);
    ASSERT_EQ(p.at("outline").size(), outline.size()) << "part " << k;
    for (std::size_t i = 0; i < outline.size(); ++i) {
      EXPECT_EQ(p.at("outline").at(i).at(0).number(), outline[i].x());
      EXPECT_EQ(p.at("outline").at(i).at(1).number(), outline[i].y());
    }
    EXPECT_EQ(p.at("thickness").number(), parts[k].object.thickness);
    EXPECT_EQ(p.at("goal").at(0).number(), parts[k].goal->x);
    EXPECT_EQ(p.at("goal").at(2).number(), parts[k].goal->yaw);
    const std::vector<double> planned = numbers(p.at("planned"));
    ASSERT_EQ(planned.size(), 2 * parts[k].planned.size());
    for (std::size_t i = 0; i < parts[k].planned.size(); ++i) {
      EXPECT_NEAR(planned[2 * i] * pose, parts[k].planned[i].x(), 0.5 * pose + 1e-12);
      EXPECT_NEAR(planned[2 * i + 1] * pose, parts[k].planned[i].y(), 0.5 * pose + 1e-12);
    }
    const std::vector<double> poses = numbers(k == 0 ? d.at("pose") : p.at("pose"));
    EXPECT_EQ(k == 0, !p.contains("pose")) << "part " << k;
    ASSERT_EQ(poses.size(), 7 * c.trajectory.size());
    for (std::size_t i = 0; i < c.trajectory.size(); ++i) {
      const da::ObjectSample& s = parts[k].trajectory[i];
      EXPECT_NEAR(poses[7 * i] * pose, s.position.x(), 0.5 * pose + 1e-12);
      EXPECT_NEAR(poses[7 * i + 1] * pose, s.position.y(), 0.5 * pose + 1e-12);
      const Eigen::Quaterniond q(poses[7 * i + 3] * quat, poses[7 * i + 4] * quat,
                                 poses[7 * i + 5] * quat, poses[7 * i + 6] * quat);
      EXPECT_LT(q.angularDistance(s.orientation), 1e-5) << "part " << k << " sample " << i;
    }
  }
}

// A multi-part page carries the overlay script once, its labels escaped; a one-part page has
// no byte of it (its bytes are those of before several parts existed).
TEST(ReplayParts, OnlyAPageOfSeveralPartsHasTheOverlay) {
  const da::test::ReplayCase c = da::test::syntheticReplay(20);
  const std::string many = da::io::replayHtml(c.scene, threeParts(c), c.fingertips);
  const std::string one = da::io::replayHtml(c.scene, c.trajectory, c.fingertips);
  EXPECT_EQ(da::test::countOf(many, "window.replayParts = {"), 1u);
  EXPECT_EQ(da::test::countOf(many, "</script>"), 4u);
  EXPECT_EQ(many.find("<disk>"), std::string::npos);  // the label cannot open an element
  EXPECT_EQ(one.find("replayParts"), std::string::npos);
  EXPECT_EQ(da::test::countOf(one, "</script>"), 3u);
  // One part through the list: the one-part page's script and the overlay around its data.
  EXPECT_EQ(many.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(one.substr(one.rfind("</script>")), many.substr(many.rfind("</script>")));
}

TEST(ReplayParts, APlannedPathIsItsWaypointsPositions) {
  const da::PosePath path({da::Pose2(0.0, 0.0, 0.0), da::Pose2(0.1, 0.0, 0.0),
                           da::Pose2(0.1, 0.0, 1.0), da::Pose2(0.1, 0.2, 1.0)},
                          {0.0, 1.0, 2.0, 3.0});
  const std::vector<da::Vec2> p = da::io::replayPlannedPath(path);
  ASSERT_EQ(p.size(), 3u);  // the turn in place adds no point
  EXPECT_EQ(p[1], da::Vec2(0.1, 0.0));
  EXPECT_EQ(p[2], da::Vec2(0.1, 0.2));
}

// @p t with sample @p i changed by @p change, and without its last @p drop samples.
template <typename Change>
da::ObjectTrajectory changed(const da::ObjectTrajectory& t, std::size_t i, Change&& change,
                             std::size_t drop = 0) {
  da::ObjectTrajectory out;
  for (std::size_t k = 0; k + drop < t.size(); ++k) {
    da::ObjectSample s = t[k];
    if (k == i) change(s);
    out.push_back(s);
  }
  return out;
}

// Mismatched parts are refused naming the function, the part and what came; no file is written.
TEST(ReplayParts, MismatchedPartsAreRefusedBeforeAnyFileIsWritten) {
  const TempDir dir("bad-parts");
  const std::string file = (dir.path / "replay.html").string();
  const da::test::ReplayCase c = da::test::syntheticReplay(8);
  auto refused = [&](const std::string& needle, auto&& spoil) {
    std::vector<da::io::ReplayPart> parts = threeParts(c);
    spoil(parts);
    da::test::expectInvalid([&] { da::io::writeReplay(file, c.scene, parts, c.fingertips); },
                            needle);
    EXPECT_EQ(dir.entries(), 0u) << "after: " << needle;
  };
  using Parts = std::vector<da::io::ReplayPart>;
  refused("writeReplay: expected at least one part, got none", [](Parts& p) { p.clear(); });
  refused("writeReplay: part 1 must have as many samples as part 0 (9), got 8", [](Parts& p) {
    p[1].trajectory = changed(
        p[1].trajectory, 0, [](auto&) {}, 1);
  });
  refused("writeReplay: part 2: sample 3 must be at part 0's time 0.15", [](Parts& p) {
    p[2].trajectory = changed(p[2].trajectory, 3, [](da::ObjectSample& x) { x.t += 1e-3; });
  });
  refused("writeReplay: part 2: trajectory sample 4 must have a unit quaternion", [](Parts& p) {
    p[2].trajectory =
        changed(p[2].trajectory, 4, [](da::ObjectSample& x) { x.orientation.coeffs() *= 2.0; });
  });
  refused("writeReplay: part 1: goal must be a finite pose within 1000 m, got (nan",
          [](Parts& p) { p[1].goal->x = da::test::kNaN; });
  refused("writeReplay: part 0: planned[1] must be finite, within 1000 m",
          [](Parts& p) { p[0].planned[1].y() = da::test::kInf; });
  std::vector<da::io::ReplayPart> parts = threeParts(c);
  parts[1].trajectory = changed(
      parts[1].trajectory, 0, [](auto&) {}, 1);
  da::test::expectInvalid([&] { da::io::replayData(c.scene, parts, c.fingertips); },
                          "replayData: part 1 must have as many samples");
  // replayParts: one entry per part of the rollout, or none where that is allowed.
  da::RolloutResult r;
  r.trajectory = c.trajectory;
  r.otherTrajectories = {parts[2].trajectory};
  const std::vector<da::ObjectSpec> objects = {parts[0].object, parts[2].object};
  da::test::expectInvalid([&] { da::io::replayParts(r, objects, {"0"}, {}, {}); },
                          "replayParts: expected one entry of labels per part (2), got 1");
  da::test::expectInvalid(
      [&] {
        da::io::replayParts(r, objects, {"0", "1"}, {da::Pose2()}, {});
      },
      "replayParts: expected one entry of goals per part (2) or none, got 1");
  const std::vector<da::io::ReplayPart> two = da::io::replayParts(r, objects, {"0", "1"}, {}, {});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].trajectory.back().position, parts[2].trajectory.back().position);
  EXPECT_FALSE(two[1].goal.has_value());
  EXPECT_NO_THROW(da::io::replayData(c.scene, two, c.fingertips));
}

}  // namespace replay_test
