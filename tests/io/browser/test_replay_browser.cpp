// The replay page (io/replay.hpp) in a real browser: headless Chromium, driven over the
// DevTools protocol (chromium.hpp), loads a replay of an 8x8 array over 400 ticks from disk
// and must render it without a JavaScript error and without fetching anything, hold one frame
// per sample, draw the object where the record puts it at any tick it is sent to (read back
// through its query API and measured in a screenshot), answer its keys and controls, and
// report its frame time; a page of two parts draws both. One browser serves every case (ctest
// runs this program as one test).
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/io/replay.hpp>

#include <gtest/gtest.h>
#include <png.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "../replay_fixture.hpp"
#include "chromium.hpp"

namespace replay_browser {

namespace da = deltaarray;
namespace fs = std::filesystem;

constexpr int kWidth = 1280, kHeight = 1000;  // the viewport, CSS pixels at scale 1
constexpr int kTicks = 400;
constexpr int kOpenTick = 37;  // the tick in the URL the page is opened with

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // row-major, 3 bytes a pixel
  const unsigned char* at(int x, int y) const {
    return &rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(x))];
  }
};

Image decodePng(const std::vector<unsigned char>& png) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, png.data(), png.size()))
    throw std::runtime_error(std::string("decodePng: ") + image.message);
  image.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr))
    throw std::runtime_error(std::string("decodePng: ") + image.message);
  return out;
}

// The object in test mode: #ff00ff on white, so a pixel's green channel tells how much of it
// the object covers (g = 255 (1 - coverage), red and blue 255). Its covered area, centroid
// and principal axis, each pixel weighted by its coverage.
struct Blob {
  double area = 0.0, x = 0.0, y = 0.0, angle = 0.0;  // px^2, px, px, rad (screen axes, y down)
  int exact = 0;                                     // pixels of exactly #ff00ff
};
Blob magenta(const Image& im) {
  auto coverage = [&](int x, int y) {
    const unsigned char* p = im.at(x, y);
    return p[0] == 255 && p[2] == 255 ? 1.0 - p[1] / 255.0 : 0.0;
  };
  Blob b;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const double a = coverage(x, y);
      b.area += a;
      b.x += a * (x + 0.5);  // a pixel's centre
      b.y += a * (y + 0.5);
      b.exact += a == 1.0;
    }
  if (b.area == 0.0) return b;
  b.x /= b.area;
  b.y /= b.area;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const double a = coverage(x, y), dx = x + 0.5 - b.x, dy = y + 0.5 - b.y;
      sxx += a * dx * dx;
      syy += a * dy * dy;
      sxy += a * dx * dy;
    }
  b.angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);  // the axis of the larger second moment
  return b;
}

class ReplayInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    start_ = std::chrono::steady_clock::now();
    record_ =
        std::make_unique<da::test::ReplayCase>(da::test::syntheticReplay(kTicks, 0.05, true, true));
    dir_ = fs::temp_directory_path() / ("deltaarray-replay-browser-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    file_ = dir_ / "replay.html";
    da::io::writeReplay(file_.string(), record_->scene, record_->trajectory, record_->fingertips);
    const char* exe = std::getenv("DELTAARRAY_CHROMIUM");
    browser_ = std::make_unique<Chromium>(exe && *exe ? exe : "/usr/bin/chromium", kWidth, kHeight);
    const auto t0 = std::chrono::steady_clock::now();
    browser_->navigate(url() + "#tick=" + std::to_string(kOpenTick));
    opened_ = browser_->evaluate("window.replay.state()");
    loadSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  static void TearDownTestSuite() {
    browser_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
    record_.reset();
    std::printf("browser test: page loaded in %.2f s; the whole suite took %.1f s\n", loadSeconds_,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  static std::string url() { return "file://" + file_.string(); }
  static std::string number(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
  static Chromium& page() { return *browser_; }
  static const da::ObjectSample& sample(int k) {
    return record_->trajectory[static_cast<std::size_t>(k)];
  }
  // The page's pixel for world point (x, y).
  static Json pixel(double x, double y) {
    return page().evaluate("replay.worldToPixel(" + number(x) + ", " + number(y) + ")");
  }
  // Sets the URL's fragment and waits for the page to apply it and paint twice.
  static Json setHash(const std::string& hash) {
    return page().evaluate(
        "new Promise(r => { addEventListener('hashchange', () => requestAnimationFrame(() => "
        "requestAnimationFrame(() => r(replay.state()))), {once: true}); location.hash = '" +
        hash + "'; })");
  }

  static inline std::chrono::steady_clock::time_point start_;
  static inline std::unique_ptr<da::test::ReplayCase> record_;
  static inline std::unique_ptr<Chromium> browser_;
  static inline fs::path dir_, file_;
  static inline Json opened_;
  static inline double loadSeconds_ = 0.0;
};

TEST_F(ReplayInBrowser, LoadsWithoutAJavaScriptErrorAndFetchesNothingElse) {
  ASSERT_EQ(opened_.type(), Json::Type::kObject) << opened_.dump();
  EXPECT_TRUE(opened_.at("ready").boolean());
  EXPECT_EQ(opened_.at("errors").size(), 0u) << opened_.at("errors").dump();
  EXPECT_EQ(page().evaluate("window.replayErrors.length").number(), 0.0);
  std::vector<std::string> requests;
  for (const Json& e : page().events()) {
    const std::string& m = e.at("method").string();
    EXPECT_NE(m, "Runtime.exceptionThrown") << e.dump();
    if (m == "Runtime.consoleAPICalled") {
      const std::string& type = e.at("params").at("type").string();
      EXPECT_TRUE(type != "error" && type != "assert") << e.dump();
    }
    if (m == "Log.entryAdded") {
      EXPECT_NE(e.at("params").at("entry").at("level").string(), "error") << e.dump();
    }
    if (m == "Network.requestWillBeSent")
      requests.push_back(e.at("params").at("request").at("url").string());
  }
  // The page itself and nothing else: no script, style, font or image from anywhere.
  ASSERT_EQ(requests.size(), 1u) << (requests.size() > 1 ? requests[1] : "");
  EXPECT_EQ(requests[0], url());
}

// The page names and draws the fault kinds from its data alone (sim/faults.hpp kFaultKinds):
// the legend lists every kind the scene has with the table's words.
TEST_F(ReplayInBrowser, LegendNamesEveryFaultKindFromTheData) {
  const std::string legend =
      page().evaluate("document.getElementById('legend').textContent").string();
  const char* words[] = {"x", "square", "dashed ring"};  // the page's words for the marks
  const char* marks[] = {"cross", "square", "dashed_ring"};
  for (const deltaarray::FaultKindInfo& kind : deltaarray::kFaultKinds) {
    std::string word;
    for (int m = 0; m < 3; ++m)
      if (std::string(kind.mark) == marks[m]) word = words[m];
    ASSERT_FALSE(word.empty()) << kind.mark;
    const std::string line =
        std::string(kind.name) + " delta (1; " + word + ": " + kind.meaning + ")";
    EXPECT_NE(legend.find(line), std::string::npos) << line << " not in: " << legend;
  }
}

TEST_F(ReplayInBrowser, OpensAtTheTickOfItsUrl) {
  EXPECT_EQ(opened_.at("tick").number(), kOpenTick);
  EXPECT_NEAR(opened_.at("t").number(), sample(kOpenTick).t, 1e-6);
  EXPECT_FALSE(opened_.at("playing").boolean());
}

TEST_F(ReplayInBrowser, HasOneFramePerSampleTicksPlusOne) {
  EXPECT_EQ(page().evaluate("replay.frames").number(), kTicks + 1.0);
  EXPECT_EQ(record_->trajectory.size(), static_cast<std::size_t>(kTicks + 1));
  EXPECT_EQ(page().evaluate("document.getElementById('scrub').max").string(),
            std::to_string(kTicks));
  EXPECT_EQ(page().evaluate("replay.seek(100000).tick").number(), kTicks);  // clamped
  EXPECT_EQ(page().evaluate("replay.seek(-3).tick").number(), 0.0);
}

// The transform the page draws with maps the array into its canvas, y up, at one scale.
TEST_F(ReplayInBrowser, ItsTransformIsASimilarityFramingTheArray) {
  const double scale = page().evaluate("replay.scale()").number();
  const Json o = pixel(0.1, 0.1), ex = pixel(0.2, 0.1), ey = pixel(0.1, 0.2);
  EXPECT_NEAR(ex.at("x").number() - o.at("x").number(), 0.1 * scale, 1e-6);
  EXPECT_NEAR(ex.at("y").number() - o.at("y").number(), 0.0, 1e-6);
  EXPECT_NEAR(ey.at("x").number() - o.at("x").number(), 0.0, 1e-6);
  EXPECT_NEAR(ey.at("y").number() - o.at("y").number(), -0.1 * scale, 1e-6);
  const Json rect = page().evaluate("replay.canvasRect()");
  const double left = rect.at("left").number(), top = rect.at("top").number();
  const double right = left + rect.at("width").number(), bottom = top + rect.at("height").number();
  double minX = 1e9, maxX = -1e9;
  for (const auto& cell : record_->scene.cells)
    for (const da::Vec2& v : cell) {
      const Json p = pixel(v.x(), v.y());
      const double x = p.at("x").number(), y = p.at("y").number();
      EXPECT_TRUE(x > left + 5 && x < right - 5 && y > top + 5 && y < bottom - 5)
          << "cell vertex (" << v.x() << ", " << v.y() << ") at pixel (" << x << ", " << y << ")";
      minX = std::min(minX, x);
      maxX = std::max(maxX, x);
    }
  EXPECT_GT(maxX - minX, 0.85 * (right - left));  // the array fills its view
  EXPECT_LT(bottom, kHeight);                     // and fits in the viewport
}

// Seeking to tick k draws the object at the record's pose of tick k (not at a neighbour's, not
// at the last): its drawn centre within a pixel, its heading within 1e-4 rad.
TEST_F(ReplayInBrowser, SeekingDrawsTheObjectWhereTheRecordSays) {
  std::vector<int> ticks = {0, 1, 2, 57, 199, 200, 333, 399, 400};
  da::Rng rng(7);
  for (int j = 0; j < 15; ++j)
    ticks.push_back(static_cast<int>(rng.uniform(0.0, kTicks + 0.999)));
  for (int k : ticks) {
    const da::ObjectSample& s = sample(k);
    const Json r = page().evaluate("(() => { const s = replay.seek(" + std::to_string(k) +
                                   "); return {s: s, p: replay.objectPixel(" + std::to_string(k) +
                                   "), w: replay.worldToPixel(" + number(s.position.x()) + ", " +
                                   number(s.position.y()) + ")}; })()");
    const Json& st = r.at("s");
    EXPECT_EQ(st.at("tick").number(), k);
    EXPECT_NEAR(st.at("t").number(), s.t, 1e-6) << "tick " << k;
    EXPECT_EQ(st.at("contacts").number(), s.contacts) << "tick " << k;
    const da::FingertipFrame& f = record_->fingertips[static_cast<std::size_t>(k)];
    int asleep = 0;
    for (int i = 0; i < f.size(); ++i)
      asleep += f.parked(i);
    EXPECT_EQ(st.at("asleep").number(), asleep) << "tick " << k;
    const double dx = r.at("p").at("x").number() - r.at("w").at("x").number();
    const double dy = r.at("p").at("y").number() - r.at("w").at("y").number();
    EXPECT_LT(std::hypot(dx, dy), 1.0) << "tick " << k << ": drawn " << r.at("p").dump()
                                       << ", the record's pose at " << r.at("w").dump();
    EXPECT_NEAR(st.at("object").at("yaw").number(), s.heading(), 1e-4) << "tick " << k;
    // The query element in the DOM says the same.
    const Json q = Json::parse(
        page().evaluate("document.getElementById('replay-query').textContent").string());
    EXPECT_EQ(q.at("tick").number(), k);
    EXPECT_NEAR(q.at("object").at("x").number(), r.at("p").at("x").number(), 1e-9);
  }
}

// What the page decoded from its data is the record: every fingertip (within the 0.1 mm
// step) and its contact, and the field, at a spread of ticks.
TEST_F(ReplayInBrowser, ItDecodesEveryFingertipAndTheFieldOfTheRecord) {
  for (int k : {0, 1, 133, 250, kTicks}) {
    const Json tips =
        page().evaluate("Array.from({length: replay.deltas}, (_, i) => replay.fingertip(" +
                        std::to_string(k) + ", i))");
    const da::FingertipFrame& f = record_->fingertips[static_cast<std::size_t>(k)];
    ASSERT_EQ(tips.size(), static_cast<std::size_t>(f.size()));
    for (int i = 0; i < f.size(); ++i) {
      const Json& t = tips.at(static_cast<std::size_t>(i));
      EXPECT_NEAR(t.at("x").number(), f.positions(i, 0), 5.1e-5) << "tick " << k << ", tip " << i;
      EXPECT_NEAR(t.at("y").number(), f.positions(i, 1), 5.1e-5) << "tick " << k << ", tip " << i;
      EXPECT_NEAR(t.at("z").number(), f.positions(i, 2), 5.1e-5) << "tick " << k << ", tip " << i;
      EXPECT_EQ(t.at("touching").boolean(), f.touching(i)) << "tick " << k << ", tip " << i;
    }
    for (int i : {0, 17, 40}) {
      const Json v =
          page().evaluate("replay.field(" + std::to_string(k) + ", " + std::to_string(i) + ")");
      const da::Vec2& e =
          record_->scene.fieldFrames[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
      EXPECT_NEAR(v.at("x").number(), e.x(), 5.1e-5) << "tick " << k << ", delta " << i;
      EXPECT_NEAR(v.at("y").number(), e.y(), 5.1e-5) << "tick " << k << ", delta " << i;
    }
  }
}

// A screenshot at a fixed tick in test mode (only the object, filled opaque #ff00ff on
// white): the pixels it covers are its footprint at the record's pose, scaled as the page
// says: area within 0.5 %, centroid within half a pixel, long axis within half a degree.
TEST_F(ReplayInBrowser, AScreenshotShowsTheObjectWhereAndAsLargeAsTheRecordSays) {
  constexpr int kTick = 250;
  const Json st = setHash("tick=" + std::to_string(kTick) + "&test");
  ASSERT_EQ(st.at("tick").number(), kTick);
  ASSERT_TRUE(st.at("test").boolean());
  const std::vector<unsigned char> png = page().screenshot();
  if (const char* keep = std::getenv("DELTAARRAY_REPLAY_SCREENSHOT")) {  // to look at it
    std::ofstream f(keep, std::ios::binary);
    f.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  }
  const Image im = decodePng(png);
  ASSERT_EQ(im.width, kWidth);
  ASSERT_EQ(im.height, kHeight);
  const Blob b = magenta(im);
  const da::ObjectSample& s = sample(kTick);
  const double scale = page().evaluate("replay.scale()").number();
  const Json w = pixel(s.position.x(), s.position.y());
  const da::ObjectSpec& obj = record_->scene.object;
  EXPECT_NEAR(b.x, w.at("x").number(), 0.5);
  EXPECT_NEAR(b.y, w.at("y").number(), 0.5);
  const double area = obj.sizeX * obj.sizeY * scale * scale;
  EXPECT_NEAR(b.area, area, 0.005 * area) << "scale " << scale << " px/m";
  EXPECT_GT(b.exact, 0.95 * area);  // filled, not outlined
  // The long side (body x) along the record's heading; screen y points down.
  const double angle = da::wrapAngle(b.angle + s.heading(), da::kPi);
  EXPECT_LT(std::abs(angle), 0.5 * da::kPi / 180.0)
      << "blob axis " << b.angle << " rad, heading " << s.heading() << " rad";
  // Out of test mode no pixel has that colour: it tells the object apart.
  const Json normal = setHash("tick=" + std::to_string(kTick));
  ASSERT_FALSE(normal.at("test").boolean());
  EXPECT_EQ(magenta(decodePng(page().screenshot())).exact, 0);
}

TEST_F(ReplayInBrowser, KeysAndControlsStepPlayAndPause) {
  auto tick = [] { return page().evaluate("replay.state().tick").number(); };
  page().evaluate("replay.seek(100)");
  page().press("ArrowRight", "ArrowRight", 39);
  EXPECT_EQ(tick(), 101);
  page().press("ArrowLeft", "ArrowLeft", 37);
  page().press("ArrowLeft", "ArrowLeft", 37);
  EXPECT_EQ(tick(), 99);
  page().press("End", "End", 35);
  EXPECT_EQ(tick(), kTicks);
  page().press("Home", "Home", 36);
  EXPECT_EQ(tick(), 0);
  page().evaluate(
      "(() => { const s = document.getElementById('scrub'); s.value = '123'; "
      "s.dispatchEvent(new Event('input')); })()");
  EXPECT_EQ(tick(), 123);
  page().evaluate("document.getElementById('fwd').click()");
  EXPECT_EQ(tick(), 124);
  page().evaluate("document.getElementById('back').click()");
  EXPECT_EQ(tick(), 123);
  page().press("+", "Equal", 187, "+");
  EXPECT_EQ(page().evaluate("replay.state().speed").number(), 2.0);
  page().press("-", "Minus", 189, "-");
  EXPECT_EQ(page().evaluate("replay.state().speed").number(), 1.0);
  const bool field = page().evaluate("replay.state().showField").boolean();
  page().press("f", "KeyF", 70, "f");
  EXPECT_NE(page().evaluate("replay.state().showField").boolean(), field);
  page().press("f", "KeyF", 70, "f");

  // Play at 4x from tick 0 for about 0.6 s: the record's clock runs at four times the pace of
  // the animation frames' (their timestamps, so the check holds on a loaded machine too), and
  // the tick shown is the one the clock is in.
  page().evaluate(
      "(() => { replay.seek(0); const e = document.getElementById('speed'); e.value = '4'; "
      "e.dispatchEvent(new Event('change')); })()");
  page().press(" ", "Space", 32, " ");
  EXPECT_TRUE(page().evaluate("replay.state().playing").boolean());
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  page().press(" ", "Space", 32, " ");
  const Json paused = page().evaluate("replay.state()");
  EXPECT_FALSE(paused.at("playing").boolean());
  const double played = paused.at("played").number(), clock = paused.at("simTime").number();
  EXPECT_GT(played, 0.1);
  EXPECT_NEAR(clock, 4.0 * played, 1e-9);
  const int shown = static_cast<int>(paused.at("tick").number());
  EXPECT_LE(sample(shown).t, clock + 1e-9);
  if (shown < kTicks) {
    EXPECT_GT(sample(shown + 1).t, clock);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(page().evaluate("replay.state().tick").number(), paused.at("tick").number());
  // Playing to the end stops there.
  page().evaluate("replay.seek(" + std::to_string(kTicks - 3) + ")");
  page().evaluate("replay.play()");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const Json end = page().evaluate("replay.state()");
  EXPECT_EQ(end.at("tick").number(), kTicks);
  EXPECT_FALSE(end.at("playing").boolean());
  page().evaluate("replay.setSpeed(1)");
}

// The goal: 60 frames per second, i.e. each frame drawn well within 16.7 ms. Measured in the
// page over 120 animation frames, each timed from its requestAnimationFrame callback to the
// end of its drawing with both canvases flushed (a pixel read back). Reported, and bounded
// only loosely: timings are not asserted tightly in tests (docs/design.md), and the machine
// is shared.
TEST_F(ReplayInBrowser, FrameTimeIsMeasuredInThePage) {
  const Json r = page().evaluate("replay.measureFrames(120)");
  const Json& draw = r.at("draw");
  const Json& interval = r.at("interval");
  std::printf(
      "replay frame time (8x8, %d ticks, headless Chromium): draw mean %.2f ms, p95 %.2f ms, "
      "max %.2f ms; frame interval mean %.2f ms, p95 %.2f ms\n",
      kTicks, draw.at("mean").number(), draw.at("p95").number(), draw.at("max").number(),
      interval.at("mean").number(), interval.at("p95").number());
  RecordProperty("draw_mean_ms", std::to_string(draw.at("mean").number()));
  RecordProperty("draw_p95_ms", std::to_string(draw.at("p95").number()));
  EXPECT_EQ(r.at("frames").number(), 120.0);
  EXPECT_GT(draw.at("mean").number(), 0.0);
  EXPECT_LT(draw.at("p95").number(), 50.0);  // a gross regression, not the 16.7 ms goal
}

// A replay of a star (10 vertices, not convex) draws the star's outline, not a box: in a
// screenshot in test mode every pixel whose centre lies more than 1.5 px inside the outline
// (at the record's pose) is fully covered and every one more than 1.5 px outside (within 4 px
// of its bounding circle, on the white canvas) is not, and
// the covered area is the star's within 0.5 % (its bounding square would be 2.4 times it).
// Last, and the page it opened is left for the first one again.
TEST_F(ReplayInBrowser, AStarIsDrawnFromItsOutline) {
  const da::PlanarShape shape = da::benchmarkShape("star");
  const da::ObjectSpec star = da::ObjectSpec::shaped(shape);
  const da::test::ReplayCase c = da::test::syntheticReplay(60, 0.05, true, true, star);
  const fs::path file = dir_ / "star.html";
  da::io::writeReplay(file.string(), c.scene, c.trajectory, c.fingertips);
  constexpr int kTick = 40;
  page().navigate("file://" + file.string() + "#tick=" + std::to_string(kTick) + "&test");
  const Json st = page().evaluate(
      "new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => "
      "r(replay.state()))))");
  ASSERT_EQ(st.at("tick").number(), kTick);
  ASSERT_TRUE(st.at("test").boolean());
  EXPECT_EQ(page().evaluate("window.replayErrors.length").number(), 0.0);
  const Image im = decodePng(page().screenshot());
  const da::ObjectSample& s = c.trajectory[kTick];
  const da::Vec2 centre = s.position.head<2>();
  const double scale = page().evaluate("replay.scale()").number();
  const Json p0 = pixel(centre.x(), centre.y());  // y up: the similarity tested above
  const double px0 = p0.at("x").number(), py0 = p0.at("y").number();
  int inside = 0, outside = 0, wrong = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const da::Vec2 w = centre + da::Vec2(x + 0.5 - px0, -(y + 0.5 - py0)) / scale;
      if ((w - centre).norm() * scale > shape.boundingRadius() * scale + 4.0) continue;  // canvas
      const double d = star.footprintSignedDistance(centre, s.heading(), w) * scale;     // px
      const unsigned char* rgb = im.at(x, y);
      const bool full = rgb[0] == 255 && rgb[1] == 0 && rgb[2] == 255;
      const bool none = rgb[0] == 255 && rgb[1] == 255 && rgb[2] == 255;
      if (d > 1.5) {
        ++inside;
        wrong += !full;
      } else if (d < -1.5) {
        ++outside;
        wrong += !none;
      }
    }
  EXPECT_GT(inside, 1000);
  EXPECT_EQ(wrong, 0) << "of " << inside << " pixels inside and " << outside << " outside";
  const Blob b = magenta(im);
  const double area = shape.area() * scale * scale;
  EXPECT_NEAR(b.area, area, 0.005 * area) << "scale " << scale << " px/m";
  EXPECT_NEAR(b.x, px0, 0.5);
  EXPECT_NEAR(b.y, py0, 0.5);
  page().navigate(url() + "#tick=" + std::to_string(kOpenTick));
}

// A page of two parts (io::writeReplay of a ReplayPart list): in test mode both parts are
// filled #ff00ff, part 0 by the page and part 1 by the parts' overlay, so the screenshot's
// magenta is both footprints where the record puts them: area within 0.5 %, centroid (the
// area-weighted one of the two centres) within half a pixel. The overlay redraws on every
// frame the page draws, also a seek, and names every part in the legend.
TEST_F(ReplayInBrowser, APageOfTwoPartsDrawsBothWhereTheRecordSays) {
  const da::test::ReplayCase c = da::test::syntheticReplay(60, 0.05, false, true);
  const da::Box2 b = da::HexGrid<8, 8>().bounds();
  std::vector<da::io::ReplayPart> parts(2);
  parts[0] = {"0 cuboid", c.scene.object, c.trajectory, c.scene.goal, {}};
  // Part 1: a small plate on the array's right, clear of part 0 at every tick.
  parts[1].label = "1 plate";
  parts[1].object = da::ObjectSpec::cuboid(0.05, 0.03, 0.01, 0.05);
  const da::Pose2 from(b.min() + da::Vec2(0.85, 0.2).cwiseProduct(b.sizes()), 0.0);
  const da::Pose2 to(b.min() + da::Vec2(0.85, 0.5).cwiseProduct(b.sizes()), 1.0);
  for (std::size_t k = 0; k < c.trajectory.size(); ++k) {
    da::ObjectSample s = c.trajectory[k];
    const da::Pose2 p = da::test::syntheticPose(from, to, static_cast<double>(k) / 60.0);
    s.position.head<2>() = p.position();
    s.orientation = Eigen::AngleAxisd(p.yaw, da::Vec3::UnitZ());
    parts[1].trajectory.push_back(s);
  }
  parts[1].goal = to;
  parts[1].planned = {from.position(), to.position()};
  const fs::path file = dir_ / "two_parts.html";
  da::io::writeReplay(file.string(), c.scene, parts, c.fingertips);
  constexpr int kTick = 30;
  page().navigate("file://" + file.string() + "#tick=" + std::to_string(kTick) + "&test");
  const Json st = page().evaluate(
      "new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => "
      "r(replay.state()))))");
  ASSERT_EQ(st.at("tick").number(), kTick);
  ASSERT_TRUE(st.at("test").boolean());
  EXPECT_EQ(page().evaluate("window.replayErrors.length").number(), 0.0);
  EXPECT_EQ(page().evaluate("replayParts.count").number(), 2.0);
  EXPECT_EQ(page().evaluate("replayParts.drawn()").number(), kTick);
  const Image im = decodePng(page().screenshot());
  const Blob blob = magenta(im);
  const double scale = page().evaluate("replay.scale()").number();
  const double a0 = c.scene.object.sizeX * c.scene.object.sizeY * scale * scale;
  const double a1 = parts[1].object.sizeX * parts[1].object.sizeY * scale * scale;
  EXPECT_NEAR(blob.area, a0 + a1, 0.005 * (a0 + a1)) << "scale " << scale << " px/m";
  const da::ObjectSample &s0 = c.trajectory[kTick], &s1 = parts[1].trajectory[kTick];
  const Json p0 = pixel(s0.position.x(), s0.position.y()),
             p1 = pixel(s1.position.x(), s1.position.y());
  EXPECT_NEAR(blob.x, (a0 * p0.at("x").number() + a1 * p1.at("x").number()) / (a0 + a1), 0.5);
  EXPECT_NEAR(blob.y, (a0 * p0.at("y").number() + a1 * p1.at("y").number()) / (a0 + a1), 0.5);
  // A seek draws the overlay over the new frame before anything else runs (a microtask).
  EXPECT_EQ(page()
                .evaluate("new Promise(r => { replay.seek(12); queueMicrotask(() => "
                          "r(replayParts.drawn())); })")
                .number(),
            12.0);
  const std::string legend =
      page().evaluate("document.getElementById('legend').textContent").string();
  for (const char* label :
       {"0 cuboid (goal faint, plan dashed)", "1 plate (goal faint, plan dashed)"})
    EXPECT_NE(legend.find(label), std::string::npos) << label << " not in: " << legend;
  page().navigate(url() + "#tick=" + std::to_string(kOpenTick));
}

}  // namespace replay_browser
