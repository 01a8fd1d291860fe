#pragma once
/// @file
/// PartFields: one field per part, each delta driven by its owner's (issue 28: several parts
/// on one array, each with its own pose controller or path tracker).

#include <type_traits>
#include <utility>
#include <vector>

#include "deltaarray/control/footprint_activation.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/field/field_traits.hpp"

namespace deltaarray {

/// A VelocityField made of one field of type @p F per part: velocity(i, p) is the field of
/// delta i's owner (FootprintActivation::owner()), zero for a delta that no part owns.
///
/// The field of an `ArrayController<Grid, Partition, Trajectory, PartFields<F>>` with a
/// FootprintActivation of as many parts; the controller's observeParts() hands the owners over
/// (assignOwners()) and, for fields that hold a reached goal (PoseFeedback), each part's hold.
/// Each part's law is closed on its own pose, as with one part:
/// @code
/// controller.observeParts(t, poses);
/// for (int k = 0; k < controller.field().parts(); ++k)
/// controller.field().part(k).measure(poses[k]);
/// @endcode
/// Capacity is fixed at construction (the fields and one owner per delta): nothing allocates
/// afterwards. Fields with walls are not supported (a wall is the array's, not a part's).
/// @tparam F a VelocityField without walls (PoseFeedback, PathTracker, RadialAttractor, ...).
template <typename F>
class PartFields {
  static_assert(is_velocity_field_v<F>, "deltaarray: PartFields needs a VelocityField type");
  static_assert(!has_walls_v<F>, "deltaarray: PartFields does not take fields with walls");

 public:
  using PartField = F;

  /// @param fields one field per part (at least one), in the activation's part order.
  /// @param deltas the number of deltas of the array (>= 1); every delta starts unowned.
  /// @throws invalid_argument for no field or fewer than one delta.
  PartFields(std::vector<F> fields, int deltas) : fields_(std::move(fields)) {
    DELTAARRAY_CHECK(!fields_.empty(), "PartFields: expected at least one field, got none");
    DELTAARRAY_CHECK(deltas >= 1, "PartFields: expected at least one delta, got " << deltas);
    owner_.assign(static_cast<std::size_t>(deltas), FootprintActivation::kNoPart);
  }

  /// VelocityField: the owner's field at delta @p index, centred at @p world_p (m/s); zero
  /// for an unowned delta. @p index must be a delta of the array (not checked: the hot path).
  Vec2 velocity(int index, const Vec2& world_p) const {
    DELTAARRAY_ASSERT(index >= 0 && index < deltas());
    const int k = owner_[static_cast<std::size_t>(index)];
    if (k < 0) return Vec2::Zero();
    return fields_[static_cast<std::size_t>(k)].velocity(index, world_p);
  }

  /// Number of parts (fields).
  int parts() const { return static_cast<int>(fields_.size()); }
  /// Number of deltas.
  int deltas() const { return static_cast<int>(owner_.size()); }
  /// Part @p k's field, to close its loop (measure()) or change its goal.
  /// @throws invalid_argument for a bad index.
  F& part(int k) {
    checkIndex(k, parts(), "PartFields::part", "part");
    return fields_[static_cast<std::size_t>(k)];
  }
  /// @copydoc part(int)
  const F& part(int k) const {
    checkIndex(k, parts(), "PartFields::part", "part");
    return fields_[static_cast<std::size_t>(k)];
  }
  /// The part that drives delta @p i, or FootprintActivation::kNoPart.
  /// @throws invalid_argument for a bad index.
  int owner(int i) const {
    checkIndex(i, deltas(), "PartFields::owner", "delta");
    return owner_[static_cast<std::size_t>(i)];
  }

  /// Takes every delta's owner from @p activation (FootprintActivation::owner()).
  /// Allocation-free.
  /// @throws invalid_argument for an activation of another number of parts or deltas.
  void assignOwners(const FootprintActivation& activation) {
    DELTAARRAY_CHECK(activation.parts() == parts() && activation.size() == deltas(),
                     "PartFields::assignOwners: expected an activation of "
                         << parts() << " parts and " << deltas() << " deltas, got "
                         << activation.parts() << " parts and " << activation.size() << " deltas");
    for (int i = 0; i < deltas(); ++i)
      owner_[static_cast<std::size_t>(i)] = activation.owner(i);
  }

 private:
  std::vector<F> fields_;
  std::vector<int> owner_;  // per delta: its part, or FootprintActivation::kNoPart
};

/// True when field @p T is a PartFields (one field per part, owners from the activation).
template <typename T>
struct is_part_fields : std::false_type {};
template <typename F>
struct is_part_fields<PartFields<F>> : std::true_type {};

/// is_part_fields<T>::value.
template <typename T>
inline constexpr bool is_part_fields_v = is_part_fields<T>::value;

}  // namespace deltaarray
