#pragma once
/// @file
/// A record's fields, listed once: the encoders that walk a record (mpi::Serializer, the JSON
/// of io/record_json.hpp) derive from the list, a compile-time guard makes the list follow
/// the struct, and fieldsAre() makes an encoder of a derived view (a few fields, or values
/// computed from them) follow the list.
///
/// A record (a plain aggregate: public members, no constructors, no base class) lists every
/// member once, as
///
///     struct Sample {
///       double t = 0.0;
///       Vec3 position = Vec3::Zero();
///       static constexpr auto fields() {
///         return std::make_tuple(field("t", &Sample::t), field("position", &Sample::position));
///       }
///     };
///     static_assert(listsEveryField<Sample>(), "Sample::fields() must list every member");
///
/// and forEachField(record, visit) calls `visit(name, member)` for each, in the list's order
/// (the order of the bytes a serializer writes). listsEveryField() counts the aggregate's
/// members (the most initialisers `T{...}` takes, each an object that converts to anything)
/// and requires the list to name as many, each once: a member added to the struct and not to
/// fields() stops the build at that static_assert. The count is exact for the member types
/// records hold (numbers, enums, strings, containers, Eigen types, records with constructors
/// such as ObjectTrajectory); a member that is itself an aggregate can be over-counted (brace
/// elision: the assert then refuses a correct list), and one that nothing converts to (a
/// reference) ends the count early, so a record with such members needs its count checked
/// by hand.

#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace deltaarray {

/// One member of a record: its name (for text encoders) and its pointer.
template <typename Record, typename Member>
struct Field {
  const char* name;
  Member Record::*member;
};

/// A Field of @p name and @p member (the entries of a record's fields() tuple).
template <typename Record, typename Member>
constexpr Field<Record, Member> field(const char* name, Member Record::*member) {
  return {name, member};
}

/// Whether @p T lists its fields (a static `fields()` returning a tuple of Field).
template <typename T, typename = void>
struct has_fields : std::false_type {};
template <typename T>
struct has_fields<T, std::void_t<decltype(T::fields())>> : std::true_type {};
template <typename T>
inline constexpr bool has_fields_v = has_fields<T>::value;

/// Calls `visit(name, record.*member)` for every field @p Record lists, in order (@p record
/// const or not: the member is passed as the record is).
template <typename Record, typename Visitor>
void forEachField(Record& record, Visitor&& visit) {
  using R = std::remove_const_t<Record>;
  static_assert(has_fields_v<R>, "forEachField: the record must list its fields (core/fields.hpp)");
  std::apply([&](const auto&... f) { (visit(f.name, record.*(f.member)), ...); }, R::fields());
}

namespace detail {
/// Converts to any type: the initialiser that counts an aggregate's members.
struct AnyInitializer {
  template <typename T>
  operator T() const;  // NOLINT(google-explicit-constructor): only used unevaluated
};

template <typename T, typename Seq, typename = void>
struct initializable_from : std::false_type {};
template <typename T, std::size_t... I>
struct initializable_from<T, std::index_sequence<I...>,
                          std::void_t<decltype(T{(void(I), AnyInitializer{})...})>>
    : std::true_type {};

/// The number of members of aggregate @p T: the most initialisers T{...} accepts.
template <typename T, std::size_t N = 0>
constexpr std::size_t aggregateMemberCount() {
  if constexpr (initializable_from<T, std::make_index_sequence<N + 1>>::value)
    return aggregateMemberCount<T, N + 1>();
  else
    return N;
}

template <typename A, typename B>
constexpr bool sameMember(const A&, const B&) {
  return false;
}
template <typename R, typename M>
constexpr bool sameMember(const Field<R, M>& a, const Field<R, M>& b) {
  return a.member == b.member;
}

/// How many of the fields in @p fs name the same member as @p a.
template <typename A, typename Tuple>
constexpr std::size_t countSame(const A& a, const Tuple& fs) {
  return std::apply(
      [&](const auto&... b) { return (std::size_t{0} + ... + (sameMember(a, b) ? 1u : 0u)); }, fs);
}

/// Whether the strings @p a and @p b are equal (constexpr, as std::strcmp is not).
constexpr bool sameName(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

/// Whether the fields of @p T are pairwise distinct members.
template <typename T>
constexpr bool distinctFields() {
  constexpr auto fs = T::fields();
  return std::apply([&](const auto&... a) { return ((countSame(a, fs) == 1) && ...); }, fs);
}
}  // namespace detail

/// Whether @p T's fields are named @p names, in this order (the names of its fields() list).
/// An encoder that writes a record's derived view rather than every field (a replay frame
/// of a pose, a CSV row of a few results) states the fields it knows of in a
///
///     static_assert(fieldsAre<ObjectSample>("t", "position", ...), "replayData: ...");
///
/// beside its code: a field added to the record (or renamed) then stops the build there
/// until the encoder has been looked at, as listsEveryField() stops it at the record.
template <typename T, typename... Names>
constexpr bool fieldsAre(const Names&... names) {
  static_assert(has_fields_v<T>, "fieldsAre: the record must list its fields (core/fields.hpp)");
  constexpr std::size_t kCount = std::tuple_size_v<decltype(T::fields())>;
  if constexpr (sizeof...(Names) != kCount) {
    return false;
  } else {
    const char* const expected[kCount + 1] = {names..., nullptr};
    std::size_t k = 0;
    bool same = true;
    std::apply(
        [&](const auto&... f) { ((same = same && detail::sameName(f.name, expected[k++])), ...); },
        T::fields());
    return same;
  }
}

/// Whether @p T::fields() names every member of the aggregate @p T, each once (file comment).
template <typename T>
constexpr bool listsEveryField() {
  static_assert(std::is_aggregate_v<T>, "listsEveryField: the record must be an aggregate");
  return has_fields_v<T> &&
         std::tuple_size_v<decltype(T::fields())> == detail::aggregateMemberCount<T>() &&
         detail::distinctFields<T>();
}

}  // namespace deltaarray
