/// @file
/// docs_tables: the tables in docs/ that are results, checked against (or rewritten from) the
/// committed result files they come from, so that a number in the docs cannot drift from the
/// run that produced it.
///
/// A generated block in a Markdown file under the docs folder is
///
///     <!-- generated: KIND ARG -->
///     ...the table...
///     <!-- end generated -->
///
/// KIND `file`: the block is the text of DOCS/ARG, as an example wrote it (a table.md).
/// KIND `translate-seeds`: the block is the table of `translate`'s summary.json files in
///   DOCS/ARG/<variant>/seed_<N>.json, one row a variant, in the order and with the command line
///   of DOCS/ARG/variants.txt (lines "<variant> <command line>"); scripts/main_job_table.sh runs
///   them and writes those files.
/// KINDs `pose-control`, `pose-control-paths`, `robustness`, `fault-detection`, `shapes`,
///   `sensorless`: the block is a table computed from DOCS/ARG, the summary.json that example
///   wrote (those examples write no table.md): pose_control's scenes or its paths, robustness's
///   cells (one row a condition, one column a policy), fault_detection's conditions, shapes'
///   shapes (one row a shape: its closed-loop scenes and the attractor's stop error),
///   sensorless' shapes (one row a shape and scene: predicted and measured rests, the plan's
///   success, the universal field's).
///
/// Usage: docs_tables [--write] DOCS
///   Without --write: exit 0 when every block equals what its files give; else exit 1, naming
///   each block that differs and printing what it should be. With --write: rewrite those blocks.
///   Exit 2 for bad usage, a malformed block or a missing file.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "deltaarray/io/json.hpp"
#include "deltaarray/io/markdown.hpp"
#include "deltaarray/io/text_file.hpp"

#include "../common/check_tool.hpp"

namespace fs = std::filesystem;
using deltaarray::io::Json;

namespace {

using deltaarray::test::readText;

const std::string kBegin = "<!-- generated: ";
const std::string kEnd = "<!-- end generated -->";

/// printf-style formatting of one number.
std::string format(const char* spec, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, v);
  return buffer;
}

/// Mean and sample standard deviation of @p v (sd 0 for one value).
struct MeanSd {
  double mean = 0;
  double sd = 0;
};

MeanSd meanSd(const std::vector<double>& v) {
  MeanSd r;
  if (v.empty()) return r;
  for (double x : v)
    r.mean += x;
  r.mean /= static_cast<double>(v.size());
  if (v.size() < 2) return r;
  double sum = 0;
  for (double x : v)
    sum += (x - r.mean) * (x - r.mean);
  r.sd = std::sqrt(sum / static_cast<double>(v.size() - 1));
  return r;
}

/// The number @p key of @p summary, or NaN where it is null or absent (a rollout that did not
/// end ok has no error to report).
double numberOr(const Json& summary, const std::string& key) {
  if (!summary.contains(key) || summary.at(key).type() != Json::Type::kNumber) return std::nan("");
  return summary.at(key).number();
}

/// The table of translate's seeds: mean ± sd of the final error, its mean in spacings, the
/// heading error where the policy controls heading, the last gait cycle's errors where the
/// summaries have them, and the time to goal.
std::string translateSeedsTable(const fs::path& dir) {
  std::istringstream variants(readText(dir / "variants.txt"));
  struct Row {
    std::string command;
    std::vector<Json> summaries;
  };
  std::vector<Row> rows;
  bool lastCycle = false;
  for (std::string line; std::getline(variants, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.find(' ');
    if (space == std::string::npos)
      throw std::runtime_error("variants.txt: no command in '" + line + "'");
    Row row{line.substr(space + 1), {}};
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir / line.substr(0, space)))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    if (files.empty())
      throw std::runtime_error("no summaries in " + (dir / line.substr(0, space)).string());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      row.summaries.push_back(Json::parse(readText(f)));
      lastCycle = lastCycle || row.summaries.back().contains("last_cycle_mean_error_spacings");
    }
    rows.push_back(std::move(row));
  }
  std::vector<std::string> header{"command",         "seeds",    "ok",
                                  "final error, mm", "spacings", "abs. heading error, deg"};
  if (lastCycle) {
    header.emplace_back("last cycle: mean, max error, spacings");
    header.emplace_back("last cycle: max heading error, deg");
  }
  header.emplace_back("time to goal, s");
  deltaarray::io::MarkdownTable table(header);
  for (const Row& row : rows) {
    std::vector<double> errorMm;
    std::vector<double> spacings;
    std::vector<double> heading;
    std::vector<double> cycleMean;
    std::vector<double> cycleMax;
    std::vector<double> cycleHeading;
    std::vector<double> toGoal;
    int ok = 0;
    bool headingControlled = false;
    for (const Json& s : row.summaries) {
      if (s.at("status").string() != "ok") continue;
      ++ok;
      headingControlled = s.at("policy").string() == "pose_feedback";
      errorMm.push_back(1e3 * numberOr(s, "final_error_m"));
      spacings.push_back(numberOr(s, "final_error_spacings"));
      heading.push_back(std::abs(numberOr(s, "final_yaw_error_deg")));
      cycleMean.push_back(numberOr(s, "last_cycle_mean_error_spacings"));
      cycleMax.push_back(numberOr(s, "last_cycle_max_error_spacings"));
      cycleHeading.push_back(numberOr(s, "last_cycle_max_heading_deg"));
      const double t = numberOr(s, "time_to_goal_s");
      if (!std::isnan(t)) toGoal.push_back(t);
    }
    const MeanSd error = meanSd(errorMm);
    std::vector<std::string> cells{
        "`" + row.command + "`",
        std::to_string(row.summaries.size()),
        std::to_string(ok),
        format("%.3g", error.mean) + " ± " + format("%.2g", error.sd),
        format("%.3g", meanSd(spacings).mean),
        headingControlled ? format("%.3g", meanSd(heading).mean) : std::string("not controlled")};
    if (lastCycle) {
      const double worst =
          cycleMax.empty() ? std::nan("") : *std::max_element(cycleMax.begin(), cycleMax.end());
      const double worstHeading = cycleHeading.empty()
                                      ? std::nan("")
                                      : *std::max_element(cycleHeading.begin(), cycleHeading.end());
      cells.push_back(format("%.3g", meanSd(cycleMean).mean) + ", " + format("%.3g", worst));
      cells.push_back(headingControlled ? format("%.3g", worstHeading)
                                        : std::string("not controlled"));
    }
    if (toGoal.empty()) {
      cells.emplace_back("—");
    } else {
      const auto [lo, hi] = std::minmax_element(toGoal.begin(), toGoal.end());
      cells.push_back(format("%.1f", *lo) + "-" + format("%.1f", *hi) + " (" +
                      std::to_string(toGoal.size()) + " of " + std::to_string(ok) + ")");
    }
    table.row(cells);
  }
  return table.str();
}

/// The number @p key of @p summary formatted with @p spec, "—" where it is null or absent.
std::string numberCell(const Json& summary, const std::string& key, const char* spec) {
  const double v = numberOr(summary, key);
  return std::isnan(v) ? std::string("—") : format(spec, v);
}

/// "mean ± sd" of the summary numbers KEY_mean and KEY_std.
std::string meanStdCell(const Json& summary, const std::string& key, const char* spec) {
  return numberCell(summary, key + "_mean", spec) + " ± " + numberCell(summary, key + "_std", spec);
}

/// pose_control's scenes (summary.json `ideal`, `defect`, `square`): final errors, success,
/// time to goal, and the last gait cycle's worst tick.
std::string poseControlTable(const fs::path& file) {
  const Json summary = Json::parse(readText(file));
  deltaarray::io::MarkdownTable table({"scene", "position (spacings)", "max", "heading (deg)",
                                       "max", "last cycle: max error, mean / worst (spacings)",
                                       "last cycle: max heading, mean / worst (deg)", "success",
                                       "time to goal (s)", "failed"});
  const std::pair<const char*, const char*> scenes[] = {
      {"ideal", "hex, ideal"}, {"defect", "hex, z-defects"}, {"square", "square array, ideal"}};
  for (const auto& [key, name] : scenes) {
    const Json& s = summary.at(key);
    table.row({name, meanStdCell(s, "position_error_spacings", "%.4f"),
               numberCell(s, "position_error_spacings_max", "%.4f"),
               meanStdCell(s, "yaw_error_deg", "%.3f"), numberCell(s, "yaw_error_deg_max", "%.2f"),
               numberCell(s, "last_cycle_max_error_spacings_mean", "%.4f") + " / " +
                   numberCell(s, "last_cycle_max_error_spacings_max", "%.4f"),
               numberCell(s, "last_cycle_max_heading_deg_mean", "%.2f") + " / " +
                   numberCell(s, "last_cycle_max_heading_deg_max", "%.2f"),
               std::to_string(s.at("succeeded").integer()) + "/" +
                   std::to_string(s.at("tasks").integer()),
               meanStdCell(s, "time_to_goal_s", "%.1f"), std::to_string(s.at("failed").integer())});
  }
  return table.str();
}

/// pose_control's paths (summary.json `paths`): cross-track, along-track and heading errors.
std::string poseControlPathsTable(const fs::path& file) {
  const Json paths = Json::parse(readText(file)).at("paths");
  deltaarray::io::MarkdownTable table({"path", "status", "cross-track RMS (mm)", "max (mm)",
                                       "along-track RMS (mm)", "heading RMS (deg)", "max (deg)"});
  for (const char* name : {"square", "circle"}) {
    const Json& p = paths.at(name);
    table.row(
        {name, p.at("status").string(), numberCell(p, "rms_cross_track_mm", "%.3f"),
         numberCell(p, "max_cross_track_mm", "%.3f"), numberCell(p, "rms_along_track_mm", "%.2f"),
         numberCell(p, "rms_yaw_error_deg", "%.3f"), numberCell(p, "max_yaw_error_deg", "%.2f")});
  }
  return table.str();
}

/// A cell's failed rollouts: the sum of its `failed` counts by status.
long long failedRollouts(const Json& cell) {
  long long n = 0;
  for (const auto& [status, count] : cell.at("failed").members())
    n += count.integer();
  return n;
}

/// robustness's cells (summary.json `cells`): one row a condition (faults, sensing, z-defects,
/// object, in the order of the file), one column a policy (in the order they first appear);
/// a cell "success %, mean position error in spacings[, N failed]", "—" where the policy did
/// not run under the condition (the open-loop attractor is not run again with the camera).
std::string robustnessTable(const fs::path& file) {
  const Json summary = Json::parse(readText(file));
  std::vector<std::string> policies;
  std::vector<std::string> conditions;
  std::vector<std::vector<std::string>> rows;     // per condition: its four describing cells
  std::vector<std::vector<std::string>> cellsOf;  // per condition: one cell per policy
  for (const Json& cell : summary.at("cells").items()) {
    const Json& c = cell.at("condition");
    const std::vector<std::string> head{c.at("faults").string(), c.at("sensing").string(),
                                        c.at("z_defects").boolean() ? "on" : "off",
                                        c.at("object").string()};
    std::string key;
    for (const std::string& h : head)
      key += h + "|";
    const std::string& policy = cell.at("policy").string();
    auto p = std::find(policies.begin(), policies.end(), policy);
    const std::size_t column = static_cast<std::size_t>(p - policies.begin());
    if (p == policies.end()) policies.push_back(policy);
    auto r = std::find(conditions.begin(), conditions.end(), key);
    const std::size_t row = static_cast<std::size_t>(r - conditions.begin());
    if (r == conditions.end()) {
      conditions.push_back(key);
      rows.push_back(head);
      cellsOf.emplace_back();
    }
    std::vector<std::string>& cells = cellsOf[row];
    if (cells.size() <= column) cells.resize(column + 1, "—");
    std::string text = format("%.0f %%", 100.0 * cell.at("success_rate").number()) + ", " +
                       numberCell(cell, "position_error_spacings_mean", "%.3f");
    const long long failed = failedRollouts(cell);
    if (failed > 0) text += ", " + std::to_string(failed) + " failed";
    cells[column] = text;
  }
  std::vector<std::string> header{"faults", "sensing", "z-defects", "object"};
  header.insert(header.end(), policies.begin(), policies.end());
  deltaarray::io::MarkdownTable table(header);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    std::vector<std::string> line = rows[k];
    cellsOf[k].resize(policies.size(), "—");
    line.insert(line.end(), cellsOf[k].begin(), cellsOf[k].end());
    table.row(line);
  }
  return table.str();
}

/// fault_detection's conditions (summary.json `cells`): top-k and top-2k hit rates through the
/// camera (bold) and with perfect sensing, chance, and the pose tasks' outcome.
std::string faultDetectionTable(const fs::path& file) {
  const Json summary = Json::parse(readText(file));
  deltaarray::io::MarkdownTable table({"faults", "probe", "tasks with observed faults (faults)",
                                       "top-k, camera", "top-k, perfect", "top-2k, camera",
                                       "top-2k, perfect", "chance k / 2k", "task success",
                                       "position error (spacings)", "heading error (deg)"});
  for (const Json& cell : summary.at("cells").items()) {
    const Json& camera = cell.at("camera");
    const Json& perfect = cell.at("perfect");
    table.row({cell.at("faults").string(), cell.at("probe").boolean() ? "on" : "off",
               std::to_string(camera.at("tasks_with_observed_faults").integer()) + " (" +
                   std::to_string(camera.at("observed_faults").integer()) + ")",
               "**" + numberCell(camera, "hit_rate_top_k", "%.2f") + "**",
               numberCell(perfect, "hit_rate_top_k", "%.2f"),
               numberCell(camera, "hit_rate_top_2k", "%.2f"),
               numberCell(perfect, "hit_rate_top_2k", "%.2f"),
               numberCell(camera, "chance_top_k", "%.2f") + " / " +
                   numberCell(camera, "chance_top_2k", "%.2f"),
               format("%.0f %%", 100.0 * cell.at("success_rate").number()),
               numberCell(cell, "position_error_spacings_mean", "%.4f"),
               numberCell(cell, "yaw_error_deg_mean", "%.2f")});
  }
  return table.str();
}

/// A scene's failed rollouts by status ("tipped 2, left_array 1"), or "0".
std::string failedByStatus(const Json& scene) {
  std::string text;
  for (const auto& [status, count] : scene.at("failed").members())
    text += (text.empty() ? "" : ", ") + status + " " + std::to_string(count.integer());
  return text.empty() ? "0" : text;
}

/// shapes' shapes (summary.json `shapes`, in its order): per closed-loop scene (ideal,
/// z-defects; the camera on in both) success, final position and heading errors and time to
/// goal, its failed rollouts by status; the open-loop attractor's stop error.
std::string shapesTable(const fs::path& file) {
  const Json summary = Json::parse(readText(file));
  deltaarray::io::MarkdownTable table(
      {"shape", "symmetry", "ideal: success", "position (spacings)", "heading (deg)",
       "time to goal (s)", "z-defects: success", "position (spacings)", "heading (deg)",
       "time to goal (s)", "failed (ideal; z-defects)", "attractor stop error (spacings)"});
  for (const auto& [name, shape] : summary.at("shapes").members()) {
    const long long symmetry = shape.at("symmetry_order").integer();
    std::vector<std::string> row{name, symmetry == 0 ? "continuous" : std::to_string(symmetry)};
    for (const char* scene : {"ideal", "defect"}) {
      const Json& s = shape.at(scene);
      row.push_back(std::to_string(s.at("succeeded").integer()) + "/" +
                    std::to_string(s.at("tasks").integer()));
      row.push_back(meanStdCell(s, "position_error_spacings", "%.4f"));
      row.push_back(meanStdCell(s, "yaw_error_deg", "%.3f"));
      row.push_back(numberCell(s, "time_to_goal_s_mean", "%.1f"));
    }
    row.push_back(failedByStatus(shape.at("ideal")) + "; " + failedByStatus(shape.at("defect")));
    row.push_back(meanStdCell(shape.at("attractor"), "position_error_spacings", "%.3f"));
    table.row(row);
  }
  return table.str();
}

/// sensorless' shapes (summary.json `shapes`, in its order), a row per shape and scene: the
/// squeeze function's period and predicted stable rest, the measured most common rest (its
/// share of the starts), the rests within 5 degrees of a predicted stable and of a predicted
/// unstable rest, the plan's success (3 degrees), the largest rest error, the position spread,
/// the mean time a rollout ran, and the universal field's success where the shape has one; a
/// shape without a squeeze function in one row that says so.
std::string sensorlessTable(const fs::path& file) {
  const Json summary = Json::parse(readText(file));
  deltaarray::io::MarkdownTable table(
      {"shape", "scene", "period T (deg)", "predicted stable rest (deg)",
       "measured: most common rest (deg, share)", "rests within 5 deg of the stable",
       "of the unstable", "plan success (3 deg)", "largest rest error (deg)",
       "position spread (spacings)", "time (s)", "universal field: success"});
  const long long starts = summary.at("starts").integer();
  auto rate = [&](const Json& scene, const char* key) {
    return std::to_string(std::lround(scene.at(key).number() * static_cast<double>(starts))) + "/" +
           std::to_string(starts);
  };
  for (const auto& [name, shape] : summary.at("shapes").members()) {
    if (!shape.contains("period_deg")) {
      table.row({name, "—", "—", "undefined (continuous symmetry)", "—", "—", "—", "—", "—", "—",
                 "—", "—"});
      continue;
    }
    // Headings modulo T in [0, T); one that would print as T (to 0.1 deg) is 0 modulo T.
    const double period = shape.at("period_deg").number();
    auto modT = [&](double deg) {
      double r = std::fmod(deg, period);
      if (r < 0.0) r += period;
      return period - r < 0.05 ? 0.0 : r;
    };
    std::string stable;
    for (const Json& s : shape.at("predicted_rest_deg").items())
      stable += (stable.empty() ? "" : ", ") + format("%.1f", modT(s.number()));
    for (const char* scene : {"ideal", "defect"}) {
      if (!shape.contains(scene)) continue;
      const Json& s = shape.at(scene);
      table.row({name, std::string(scene) == "ideal" ? "ideal" : "z-defects",
                 numberCell(shape, "period_deg", "%.0f"), stable,
                 format("%.1f", modT(s.at("measured_rest_mode_deg").number())) + " (" +
                     format("%.0f %%", 100.0 * s.at("measured_rest_mode_share").number()) + ")",
                 rate(s, "rest_match_rate"), rate(s, "unstable_rest_rate"),
                 "**" + rate(s, "plan_success_rate") + "**",
                 numberCell(s, "rest_error_deg_max", "%.1f"),
                 numberCell(s, "position_spread_spacings", "%.3f"), numberCell(s, "time_s", "%.1f"),
                 s.contains("universal_success_rate") ? rate(s, "universal_success_rate") : "—"});
    }
  }
  return table.str();
}

/// What the block `KIND ARG` must hold.
std::string expectedBlock(const fs::path& docs, const std::string& kind, const std::string& arg) {
  if (kind == "file") return readText(docs / arg);
  if (kind == "translate-seeds") return translateSeedsTable(docs / arg);
  if (kind == "pose-control") return poseControlTable(docs / arg);
  if (kind == "pose-control-paths") return poseControlPathsTable(docs / arg);
  if (kind == "robustness") return robustnessTable(docs / arg);
  if (kind == "fault-detection") return faultDetectionTable(docs / arg);
  if (kind == "shapes") return shapesTable(docs / arg);
  if (kind == "sensorless") return sensorlessTable(docs / arg);
  throw std::runtime_error("unknown kind '" + kind +
                           "' (expected file, translate-seeds, pose-control, pose-control-paths, "
                           "robustness, fault-detection, shapes or sensorless)");
}

/// Checks (or rewrites) every generated block of one Markdown file; returns the number of
/// blocks that differ from their files.
int processFile(const fs::path& docs, const fs::path& path, bool write) {
  const std::string text = readText(path);
  std::string out;
  int stale = 0;
  std::size_t pos = 0;
  for (std::size_t begin; (begin = text.find(kBegin, pos)) != std::string::npos;) {
    const std::size_t headerEnd = text.find(" -->\n", begin);
    const std::size_t end = text.find(kEnd, begin);
    if (headerEnd == std::string::npos || end == std::string::npos || end < headerEnd)
      throw std::runtime_error(path.string() + ": a generated block without its end marker");
    std::istringstream header(
        text.substr(begin + kBegin.size(), headerEnd - begin - kBegin.size()));
    std::string kind;
    std::string arg;
    header >> kind >> arg;
    const std::size_t bodyBegin = headerEnd + 5;
    const std::string body = text.substr(bodyBegin, end - bodyBegin);
    const std::string expected = expectedBlock(docs, kind, arg);
    out += text.substr(pos, bodyBegin - pos) + expected;
    if (body != expected) {
      ++stale;
      std::cerr << path.string() << ": the block '" << kind << " " << arg
                << "' differs from its files." << (write ? " Rewritten." : " It should read:\n")
                << (write ? "" : expected) << "\n";
    }
    pos = end;
  }
  out += text.substr(pos);
  if (write && stale > 0) deltaarray::io::writeTextAtomically(path.string(), out, "docs_tables");
  return stale;
}

}  // namespace

int main(int argc, char** argv) {
  const auto args = deltaarray::test::parseCheckToolArgs(argc, argv, "docs_tables", "DOCS_DIR");
  if (!args) return 2;
  const bool write = args->write;
  try {
    const fs::path docs = fs::weakly_canonical(fs::absolute(args->dir));
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(docs))
      if (entry.path().extension() == ".md") files.push_back(entry.path());
    const fs::path readme = docs.parent_path() / "README.md";
    if (fs::exists(readme)) files.push_back(readme);
    std::sort(files.begin(), files.end());
    int stale = 0;
    int blocks = 0;
    for (const fs::path& f : files) {
      const std::string text = readText(f);
      for (std::size_t p = 0; (p = text.find(kBegin, p)) != std::string::npos; p += kBegin.size())
        ++blocks;
      stale += processFile(docs, f, write);
    }
    if (blocks == 0) {
      std::cerr << "docs_tables: no generated block under " << docs.string() << "\n";
      return 2;
    }
    std::cout << "docs_tables: " << blocks << " generated blocks, " << stale
              << (write ? " rewritten\n" : " differ from their result files\n");
    if (!write && stale > 0) {
      std::cout << "Regenerate with scripts/main_job_table.sh (the main job's runs) or rerun the "
                   "example that wrote the file; then docs_tables --write docs.\n";
    }
    return write || stale == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "docs_tables: " << e.what() << "\n";
    return 2;
  }
}
