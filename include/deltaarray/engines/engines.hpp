#pragma once
/// @file
/// The physics engines chosen by name at run time (target deltaarray::engines): the registry of
/// every engine the library has, withEngine(), which calls a generic function once with the tag
/// of the engine a name picks, so that a program written as `template <typename Engine> int
/// run(...)` runs on any of them, and the names a usage line offers.
///
/// It is the one header that includes every engine built, so it lives in neither engine's folder
/// (each knows only itself) nor in sim/ (the core target, which knows no engine). An engine's
/// CMake target defines DELTAARRAY_HAVE_<ENGINE>=1 and deltaarray::engines links every engine
/// target the build found; this header includes the engines whose macro is set.
///
/// Adding an engine (docs/extending.md, "A physics engine") is its folder, its CMake
/// target, and its entry in the registry below: its name in kEngines and, under its macro, its
/// umbrella header and its EngineSlot. Nothing here switches on engine types: what a program
/// asks of every engine beyond sim/physics_engine.hpp are presets of the engine's own options
/// (checkRegisteredEngine()).

#include <cstddef>
#include <iterator>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"  // detail::sameName
#include "deltaarray/sim/physics_engine.hpp"

namespace deltaarray {

/// One engine of the registry, whether or not this program was built with it.
struct EngineEntry {
  const char* name;   ///< E::kName: as --engine and summary.json spell it
  const char* title;  ///< as a sentence names it ("MuJoCo")
  const char* build;  ///< how to build it into a program without it (withEngine()'s hint)
};

/// The registry: every engine of the library, in the order usage lines list them (the first
/// one built is the default). Entry I's engine is EngineSlot<I>::type.
inline constexpr EngineEntry kEngines[] = {
    {"simbody", "Simbody",
     "install Simbody 3.7 and libccd (libsimbody-dev libccd-dev) and reconfigure with "
     "DELTAARRAY_WITH_SIMBODY=ON"},
    {"mujoco", "MuJoCo", "install libmujoco-dev and reconfigure with DELTAARRAY_WITH_MUJOCO=ON"},
};

/// Number of engines in the registry.
inline constexpr std::size_t kEngineCount = std::size(kEngines);

/// The engine of registry entry @p I in this program: `type` is its class when the program
/// links the engine's target (the specializations below), void otherwise.
template <std::size_t I>
struct EngineSlot {
  using type = void;
};

}  // namespace deltaarray

// ---- The registry's engines, each under the macro its CMake target defines ----------------
#if DELTAARRAY_HAVE_SIMBODY
#include "deltaarray/simbody/simbody.hpp"
template <>
struct deltaarray::EngineSlot<0> {
  using type = simbody::Engine;
};
#endif
#if DELTAARRAY_HAVE_MUJOCO
#include "deltaarray/mujoco/mujoco.hpp"
template <>
struct deltaarray::EngineSlot<1> {
  using type = mujoco::Engine;
};
#endif
// ---- end of the registry -------------------------------------------------------------------

namespace deltaarray {

/// Names an engine type as a value (withEngine()'s argument): `typename decltype(tag)::Engine`.
template <typename E>
struct EngineTag {
  using Engine = E;
};

namespace detail {
template <typename E, typename = void>
struct has_pose_control_preset : std::false_type {};
template <typename E>
struct has_pose_control_preset<
    E, std::void_t<decltype(typename E::Options(E::Options::poseControl()))>> : std::true_type {};

template <typename E, typename = void>
struct has_step_cap_preset : std::false_type {};
template <typename E>
struct has_step_cap_preset<E,
                           std::void_t<decltype(typename E::Options(E::Options::stepsAtMost(0.0)))>>
    : std::true_type {};

// Whether registry entry I is built into this program.
template <std::size_t I>
inline constexpr bool kEngineBuilt = !std::is_void_v<typename EngineSlot<I>::type>;

template <std::size_t... I>
constexpr std::size_t firstBuiltEngine(std::index_sequence<I...>) {
  const bool built[] = {kEngineBuilt<I>...};
  for (std::size_t i = 0; i < sizeof...(I); ++i)
    if (built[i]) return i;
  return sizeof...(I);
}

// "a", "a or b", "a, b or c": the names of the entries @p pick accepts.
template <typename Pick>
std::string joinEngineNames(Pick pick) {
  std::vector<const char*> names;
  for (std::size_t i = 0; i < kEngineCount; ++i)
    if (pick(i)) names.push_back(kEngines[i].name);
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

template <std::size_t... I>
std::string builtEngineNames(std::index_sequence<I...>) {
  const bool built[] = {kEngineBuilt<I>...};
  return joinEngineNames([&](std::size_t i) { return built[i]; });
}
}  // namespace detail

/// Index in kEngines of the first engine this program was built with (the default engine).
inline constexpr std::size_t kDefaultEngine =
    detail::firstBuiltEngine(std::make_index_sequence<kEngineCount>{});
static_assert(kDefaultEngine < kEngineCount,
              "deltaarray/engines/engines.hpp: no physics engine is built into this program: "
              "link deltaarray::engines (it exists when CMake found Simbody or MuJoCo)");

/// Fails to compile, with a message naming what is missing, unless E can be registry entry
/// @p I: a physics engine (checkPhysicsEngine()) named kEngines[I].name whose options have the
/// presets programs choose by purpose, never by engine type:
/// - `static Options poseControl()`: the options pose control runs with;
/// - `static Options stepsAtMost(double maxStepSize)`: the defaults with internal steps of at
///   most maxStepSize s (0: the defaults); @throws invalid_argument for a negative or
///   non-finite maxStepSize.
template <typename E, std::size_t I>
constexpr bool checkRegisteredEngine() {
  static_assert(checkPhysicsEngine<E>());
  static_assert(detail::sameName(E::kName, kEngines[I].name),
                "deltaarray/engines/engines.hpp: EngineSlot<I>'s engine must be named "
                "kEngines[I].name (E::kName)");
  static_assert(detail::has_pose_control_preset<E>::value,
                "deltaarray: a registered engine's Options need static Options poseControl() "
                "(docs/extending.md, \"A physics engine\")");
  static_assert(detail::has_step_cap_preset<E>::value,
                "deltaarray: a registered engine's Options need static Options "
                "stepsAtMost(double maxStepSize) (docs/extending.md, \"A physics engine\")");
  return true;
}

/// The default engine's name: the first of kEngines this program was built with ("simbody").
inline const char* defaultEngine() {
  return kEngines[kDefaultEngine].name;
}

/// Every engine name of the registry, built into this program or not, in the registry's order
/// (the choices of an `--engine` flag: withEngine() tells an engine the program lacks from an
/// unknown one).
inline std::vector<std::string> engineNames() {
  std::vector<std::string> names;
  for (const EngineEntry& e : kEngines)
    names.emplace_back(e.name);
  return names;
}

namespace detail {
template <std::size_t I, typename R, typename F>
R withEngineFrom(const std::string& name, F&& f) {
  if constexpr (I == kEngineCount) {
    throw invalid_argument("withEngine: unknown engine '" + name + "', expected " +
                           joinEngineNames([](std::size_t) { return true; }));
  } else {
    if (name != kEngines[I].name) return withEngineFrom<I + 1, R>(name, std::forward<F>(f));
    if constexpr (kEngineBuilt<I>) {
      using E = typename EngineSlot<I>::type;
      static_assert(checkRegisteredEngine<E, I>());
      static_assert(std::is_same_v<R, decltype(std::forward<F>(f)(EngineTag<E>{}))>,
                    "withEngine: the function must return the same type for every engine");
      return std::forward<F>(f)(EngineTag<E>{});
    } else {
      throw invalid_argument(std::string("withEngine: engine '") + name +
                             "' was requested, but this program was built without " +
                             kEngines[I].title + " (hint: " + kEngines[I].build + ", or use " +
                             builtEngineNames(std::make_index_sequence<kEngineCount>{}) + ")");
    }
  }
}
}  // namespace detail

/// Calls @p f(EngineTag<E>{}) for the engine E named @p name (a kEngines name, E::kName) and
/// returns what it returns (every engine's call must return the same type).
/// @throws invalid_argument for a name not in kEngines (naming the choices), or the name of an
///   engine this program was built without (saying so, and how to build it in).
template <typename F>
decltype(auto) withEngine(const std::string& name, F&& f) {
  using Default = typename EngineSlot<kDefaultEngine>::type;
  using R = decltype(std::forward<F>(f)(EngineTag<Default>{}));
  return detail::withEngineFrom<0, R>(name, std::forward<F>(f));
}

}  // namespace deltaarray
