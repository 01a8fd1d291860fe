#pragma once
// Shared by the experiment programs: one controller + simulator per worker thread, and one
// translation rollout with a given field.

#include <deltaarray/deltaarray.hpp>
#include <deltaarray/simbody/simbody.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace examples {

// A controller and the simulator bound to it; one per thread (neither is thread safe).
template <typename Controller>
struct SimWorker {
  Controller controller;
  std::unique_ptr<deltaarray::simbody::ArraySimulator<Controller>> sim;

  SimWorker(Controller c, const deltaarray::ObjectSpec& object,
            const deltaarray::simbody::SceneOptions& scene)
      : controller(std::move(c)) {
    sim = std::make_unique<deltaarray::simbody::ArraySimulator<Controller>>(controller, object,
                                                                            scene);
  }
};

// What a translation rollout did: its status, final position and (optionally) the path.
struct Outcome {
  bool ok = false;
  std::string status;
  deltaarray::Vec2 final = deltaarray::Vec2::Zero();
  std::vector<deltaarray::Vec2> path;
};

// Runs @p field from @p start for @p ticks control ticks on worker @p w.
template <typename Controller>
Outcome translate(SimWorker<Controller>& w, const typename Controller::FieldType& field,
                  const deltaarray::Vec2& start, int ticks, bool keepPath) {
  w.controller.field() = field;
  deltaarray::RolloutRequest req;
  req.start.position = start;
  req.ticks = ticks;
  const deltaarray::RolloutResult r = w.sim->rollout(req);
  Outcome o;
  o.ok = r.ok();
  o.status = deltaarray::toString(r.status);
  if (!r.trajectory.empty()) o.final = r.trajectory.back().position.head<2>();
  if (keepPath)
    for (std::size_t k = 0; k < r.trajectory.size(); ++k)
      o.path.push_back(r.trajectory[k].position.head<2>());
  return o;
}

// "mean ± std" of an error summary, scaled (e.g. to delta spacings).
inline std::string meanStd(const deltaarray::ErrorSummary& s, double scale) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f ± %.3f", s.mean * scale, s.stddev * scale);
  return buf;
}

}  // namespace examples
