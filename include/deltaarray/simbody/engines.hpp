#pragma once
/// @file
/// The physics engines this program was built with, chosen by name at run time: withEngine()
/// calls a generic function once with the tag of the named engine, so a program written as
/// `template <typename Engine> int run(...)` runs on any of them. Simbody (this module) is
/// always there; MuJoCo when the program links deltaarray::mujoco, whose target defines
/// DELTAARRAY_HAVE_MUJOCO.

#include <string>
#include <type_traits>
#include <utility>

#include "deltaarray/core/error.hpp"
#include "deltaarray/sim/physics_engine.hpp"
#include "deltaarray/sim/world.hpp"
#include "deltaarray/simbody/simbody.hpp"
#if DELTAARRAY_HAVE_MUJOCO
#include "deltaarray/mujoco/mujoco.hpp"
#endif

namespace deltaarray {

/// Names an engine type as a value (withEngine's argument): `typename decltype(tag)::Engine`.
template <typename E>
struct EngineTag {
  using Engine = E;
};

/// Whether this program was built with the MuJoCo engine (deltaarray::mujoco).
#if DELTAARRAY_HAVE_MUJOCO
inline constexpr bool kHaveMujoco = true;
#else
inline constexpr bool kHaveMujoco = false;
#endif

/// The engine names withEngine() knows, as a usage line spells them.
inline constexpr const char* kEngineChoices = "simbody or mujoco";

/// Calls @p f(EngineTag<E>{}) for the engine named @p name ("simbody", "mujoco"; E::kName)
/// and returns what it returns (every engine's call must return the same type).
/// @throws invalid_argument for an unknown name, or "mujoco" in a program built without it.
template <typename F>
decltype(auto) withEngine(const std::string& name, F&& f) {
  if (name == simbody::Engine::kName) return std::forward<F>(f)(EngineTag<simbody::Engine>{});
#if DELTAARRAY_HAVE_MUJOCO
  if (name == mujoco::Engine::kName) return std::forward<F>(f)(EngineTag<mujoco::Engine>{});
#else
  DELTAARRAY_CHECK(name != "mujoco",
                   "withEngine: engine 'mujoco' was requested, but this program was built "
                   "without MuJoCo (hint: install libmujoco-dev and reconfigure with "
                   "DELTAARRAY_WITH_MUJOCO=ON, or use simbody)");
#endif
  throw invalid_argument("withEngine: unknown engine '" + name + "', expected " + kEngineChoices);
}

/// The options pose control runs engine E with: simbody::poseControlOptions() (a tighter
/// accuracy, docs/physics.md), E's defaults for every other engine.
template <typename E>
typename E::Options poseControlOptionsFor() {
  if constexpr (std::is_same_v<E, simbody::Engine>) {
    return simbody::poseControlOptions();
  } else {
    return typename E::Options{};
  }
}

/// Builds engine E once for @p world with @p fingertips still fingertips and discards it: a
/// world (or options) E cannot represent is refused here, with E's named error, before a
/// program starts its rollouts (e.g. in worker threads).
/// @throws invalid_argument what E's constructor throws (and World::validate()).
template <typename E>
void checkEngineAccepts(const World& world, int fingertips, const typename E::Options& options) {
  static_assert(checkPhysicsEngine<E>());
  class Still final : public FingertipSource {
   public:
    explicit Still(int n) : n_(n) {}
    int fingertipCount() const override { return n_; }
    void fingertips(double, PointMatrix& P, PointMatrix& V) const override {
      P.setZero();
      V.setZero();
    }

   private:
    int n_;
  };
  const Still source(fingertips);
  const E engine(world, fingertips, source, options);
  (void)engine;
}

}  // namespace deltaarray
