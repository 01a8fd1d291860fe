// The measured single-squeeze rests of examples/sensorless.cpp (docs/figures/sensorless/
// rests.csv, no new simulation) against the continuum squeeze function (squeezeFunction())
// and the discrete one of the 8x8 hex array (discreteSqueezeFunction(), lattice fixed to the
// squeeze line midway between two rows, the part at the discrete force balance, the
// experiment's linear zone of one spacing): per shape and scene, the predicted stable
// headings, the rests within 5 degrees of one (modulo the period), with the share of the
// period so covered (chance), and the rests within 5 degrees of the rest the model's flow
// takes the rollout's own start heading to (SqueezeFunction::rest()). Argument 2: the
// positions along the line are its square (default 8).
// Header-only; build and run from the repository root:
//   g++ -std=c++17 -O2 -Iinclude -I/usr/include/eigen3 scripts/sensorless_discrete_compare.cpp
//     -o build/compare && build/compare docs/figures/sensorless/rests.csv
#include <deltaarray/geometry/geometry.hpp>
#include <deltaarray/grid/grid.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace da = deltaarray;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s rests.csv [offsets]\n", argv[0]);
    return 2;
  }
  const int offsets = argc > 2 ? std::stoi(argv[2]) : 8;
  const double spacing = da::HexGrid8x8().spacing();
  const double pitch = 0.5 * std::sqrt(3.0) * spacing;
  struct Row {
    int shape, scene, field;
    double startDeg, yawDeg;
  };
  std::vector<Row> rows;
  std::ifstream in(argv[1]);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ss, cell, ','))
      v.push_back(std::stod(cell));
    if (v.size() < 14 || v[13] != 1.0) continue;  // ok rollouts only
    rows.push_back(
        {static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]), v[6], v[9]});
  }
  auto within = [](double yawDeg, const da::SqueezeFunction& f) {
    for (const double s : f.stable)
      if (std::abs(da::wrapAngle(yawDeg * da::kRadPerDeg - s, f.period)) <= 5.0 * da::kRadPerDeg)
        return true;
    return false;
  };
  auto list = [](const da::SqueezeFunction& f) {
    std::string out;
    for (const double s : f.stable) {
      char b[32];
      std::snprintf(b, sizeof b, "%s%.1f", out.empty() ? "" : ", ",
                    std::fmod(s, f.period) * da::kDegPerRad);
      out += b;
    }
    return out;
  };
  // The share of the period within 5 degrees of a predicted stable heading: what a rest
  // uniform over the period would score (many stable headings cover much of it).
  // Whether the rest @p yawDeg is within 5 degrees of where @p f's flow takes the start
  // heading @p startDeg (SqueezeFunction::rest(), the squeeze line along world x).
  auto fromStart = [](double startDeg, double yawDeg, const da::SqueezeFunction& f) {
    const double predicted = f.rest(startDeg * da::kRadPerDeg);
    return std::abs(da::wrapAngle(yawDeg * da::kRadPerDeg - predicted, f.period)) <=
           5.0 * da::kRadPerDeg;
  };
  auto coverage = [&](const da::SqueezeFunction& f) {
    int hit = 0;
    constexpr int kSteps = 3600;
    for (int k = 0; k < kSteps; ++k)
      hit += within((k + 0.5) / kSteps * f.period * da::kDegPerRad, f) ? 1 : 0;
    return static_cast<double>(hit) / kSteps;
  };
  std::printf(
      "| shape | scene | continuum stable (deg) | discrete stable (deg) | discrete unstable "
      "(deg) | rests within 5 deg of a stable heading: continuum (chance) | discrete (chance) | "
      "rest within 5 deg of where the model takes its start heading: continuum | discrete |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  int shapeIndex = 0;
  int totals[2][4] = {};
  for (const char* name : da::benchmarkShapeNames()) {
    const da::PlanarShape shape = da::benchmarkShape(name);
    if (shape.isCircle()) {
      ++shapeIndex;
      continue;
    }
    const da::SqueezeFunction c = da::squeezeFunction(shape);
    const da::SqueezeFunction d = da::discreteSqueezeFunction(
        shape, da::SqueezeLattice::hexRows(spacing, 0.5 * pitch, spacing, offsets), 90);
    std::string unstable;
    for (const double u : d.unstable) {
      char b[32];
      std::snprintf(b, sizeof b, "%s%.1f", unstable.empty() ? "" : ", ", u * da::kDegPerRad);
      unstable += b;
    }
    for (int scene = 0; scene < 2; ++scene) {
      int n = 0, nc = 0, nd = 0, sc = 0, sd = 0;
      for (const Row& r : rows) {
        if (r.shape != shapeIndex || r.scene != scene || r.field != 0) continue;
        ++n;
        nc += within(r.yawDeg, c) ? 1 : 0;
        nd += within(r.yawDeg, d) ? 1 : 0;
        sc += fromStart(r.startDeg, r.yawDeg, c) ? 1 : 0;
        sd += fromStart(r.startDeg, r.yawDeg, d) ? 1 : 0;
      }
      totals[scene][0] += nc;
      totals[scene][1] += nd;
      std::printf("| %s | %s | %s | %s | %s | %d/%d (%.0f %%) | %d/%d (%.0f %%) | %d | %d |\n",
                  name, scene == 0 ? "ideal" : "z-defects", list(c).c_str(), list(d).c_str(),
                  unstable.c_str(), nc, n, 100.0 * coverage(c), nd, n, 100.0 * coverage(d), sc, sd);
      totals[scene][2] += sc;
      totals[scene][3] += sd;
    }
    ++shapeIndex;
  }
  std::printf(
      "totals, within 5 deg of a stable heading: ideal continuum %d discrete %d, z-defects "
      "continuum %d discrete %d; the rest predicted from the start: ideal continuum %d "
      "discrete %d, z-defects continuum %d discrete %d\n",
      totals[0][0], totals[0][1], totals[1][0], totals[1][1], totals[0][2], totals[0][3],
      totals[1][2], totals[1][3]);
  return 0;
}
