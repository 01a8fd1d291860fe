#pragma once
/// @file
/// Explicit byte serialisation of the outcomes that deltaarray::mpi gathers across ranks.
///
/// Every field is written on its own, in a fixed order, never a struct's memory as a whole:
/// padding bytes and layout stay out of the stream, and a double travels as its 8 raw bytes,
/// so a gathered outcome is bit-identical to the one its rank computed (NaN payloads and
/// signed zeros included). Ranks must share the byte order and the build (a cluster of one
/// architecture running one binary), which MPI_BYTE transfers assume anyway.
///
/// A type is serialisable when `Serializer<T>` is specialised with
///
///     static void write(ByteWriter& w, const T& value);
///     static void read(ByteReader& r, T& value);
///
/// Provided here: bool, integral and enum types, double, std::string, std::vector, std::map,
/// fixed and dynamic Eigen matrices of doubles, quaternions, ObjectTrajectory, and every record
/// that lists its fields (core/fields.hpp: ObjectSample, FingertipFrame, TranslationOutcome,
/// GaitEpisode), written field by field from that list.
///
/// Byte packing only: this header needs no MPI (it includes no <mpi.h>), so the round trips
/// are tested in the ordinary build (tests/mpi/test_serialize.cpp, built with or without MPI).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/fields.hpp"
#include "deltaarray/sim/fingertip_record.hpp"
#include "deltaarray/sim/object_trajectory.hpp"
#include "deltaarray/tasks/evaluation.hpp"
#include "deltaarray/tasks/gait_episode.hpp"

namespace deltaarray::mpi {

/// Appends values to a byte buffer (see Serializer).
class ByteWriter {
 public:
  /// Appends the @p size bytes at @p data.
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    buffer_.insert(buffer_.end(), p, p + size);
  }
  /// Appends @p value with Serializer<T>.
  template <typename T>
  void put(const T& value);

  const std::vector<unsigned char>& buffer() const { return buffer_; }
  std::vector<unsigned char>& buffer() { return buffer_; }

 private:
  std::vector<unsigned char> buffer_;
};

/// Reads values back from a byte range written by ByteWriter.
class ByteReader {
 public:
  /// Reads from the @p size bytes at @p data (not copied: they must outlive the reader).
  ByteReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}

  /// Copies the next @p size bytes to @p out.
  /// @throws std::runtime_error when fewer remain (a corrupt or truncated stream).
  void bytes(void* out, std::size_t size) {
    if (size > size_ - pos_)
      throw std::runtime_error("deltaarray::mpi::ByteReader: expected " + std::to_string(size) +
                               " more bytes at offset " + std::to_string(pos_) + ", got " +
                               std::to_string(size_ - pos_));
    if (size > 0) std::memcpy(out, data_ + pos_, size);
    pos_ += size;
  }
  /// Reads a T with Serializer<T>.
  template <typename T>
  void get(T& value);
  /// Reads and returns a T (default-constructed first).
  template <typename T>
  T get() {
    T value{};
    get(value);
    return value;
  }
  /// A count of elements that follow, checked against the bytes left (each element takes at
  /// least @p minElementBytes) so that a corrupt count cannot make a huge allocation.
  std::size_t count(std::size_t minElementBytes) {
    std::uint64_t n = 0;
    bytes(&n, sizeof n);
    if (minElementBytes > 0 && n > (size_ - pos_) / minElementBytes)
      throw std::runtime_error("deltaarray::mpi::ByteReader: a count of " + std::to_string(n) +
                               " elements at offset " + std::to_string(pos_) +
                               " exceeds the bytes left (" + std::to_string(size_ - pos_) + ")");
    return static_cast<std::size_t>(n);
  }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// How a T is written and read; specialise it for your own outcome types (file comment).
template <typename T, typename = void>
struct Serializer;

template <typename T>
void ByteWriter::put(const T& value) {
  Serializer<T>::write(*this, value);
}
template <typename T>
void ByteReader::get(T& value) {
  Serializer<T>::read(*this, value);
}

/// Arithmetic and enum types: their bytes as the machine holds them (no padding exists in a
/// scalar). bool travels as one byte 0/1.
template <typename T>
struct Serializer<T, std::enable_if_t<std::is_arithmetic_v<T> || std::is_enum_v<T>>> {
  static void write(ByteWriter& w, const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      const unsigned char b = v ? 1 : 0;
      w.bytes(&b, 1);
    } else {
      w.bytes(&v, sizeof v);
    }
  }
  static void read(ByteReader& r, T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      unsigned char b = 0;
      r.bytes(&b, 1);
      v = b != 0;
    } else {
      r.bytes(&v, sizeof v);
    }
  }
};

template <>
struct Serializer<std::string> {
  static void write(ByteWriter& w, const std::string& s) {
    w.put(static_cast<std::uint64_t>(s.size()));
    w.bytes(s.data(), s.size());
  }
  static void read(ByteReader& r, std::string& s) {
    s.resize(r.count(1));
    r.bytes(s.data(), s.size());
  }
};

template <typename T, typename A>
struct Serializer<std::vector<T, A>> {
  static void write(ByteWriter& w, const std::vector<T, A>& v) {
    w.put(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v)
      w.put(x);
  }
  static void read(ByteReader& r, std::vector<T, A>& v) {
    v.clear();
    v.resize(r.count(1));
    for (T& x : v)
      r.get(x);
  }
};

template <typename K, typename V, typename C, typename A>
struct Serializer<std::map<K, V, C, A>> {
  static void write(ByteWriter& w, const std::map<K, V, C, A>& m) {
    w.put(static_cast<std::uint64_t>(m.size()));
    for (const auto& [k, v] : m) {
      w.put(k);
      w.put(v);
    }
  }
  static void read(ByteReader& r, std::map<K, V, C, A>& m) {
    m.clear();
    const std::size_t n = r.count(2);
    for (std::size_t i = 0; i < n; ++i) {
      K k{};
      V v{};
      r.get(k);
      r.get(v);
      m.emplace(std::move(k), std::move(v));
    }
  }
};

/// Eigen matrices of doubles (fixed or dynamic size): rows, cols, then the coefficients in
/// column-major order.
template <int R, int C, int O, int MR, int MC>
struct Serializer<Eigen::Matrix<double, R, C, O, MR, MC>> {
  using M = Eigen::Matrix<double, R, C, O, MR, MC>;
  static void write(ByteWriter& w, const M& m) {
    w.put(static_cast<std::int64_t>(m.rows()));
    w.put(static_cast<std::int64_t>(m.cols()));
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        w.put(m(i, j));
  }
  static void read(ByteReader& r, M& m) {
    const auto rows = r.get<std::int64_t>();
    const auto cols = r.get<std::int64_t>();
    const bool fits =
        rows >= 0 && cols >= 0 && (R == Eigen::Dynamic || rows == R) &&
        (C == Eigen::Dynamic || cols == C) &&
        (cols == 0 || static_cast<std::uint64_t>(rows) <=
                          r.remaining() / sizeof(double) / static_cast<std::uint64_t>(cols));
    if (!fits)
      throw std::runtime_error("deltaarray::mpi::Serializer<Eigen::Matrix>: expected a " +
                               std::to_string(R) + " x " + std::to_string(C) +
                               " matrix (-1: any) within the bytes left, got " +
                               std::to_string(rows) + " x " + std::to_string(cols));
    m.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        r.get(m(i, j));
  }
};

template <>
struct Serializer<Eigen::Quaterniond> {
  static void write(ByteWriter& w, const Eigen::Quaterniond& q) {
    w.put(Eigen::Vector4d(q.coeffs()));
  }
  static void read(ByteReader& r, Eigen::Quaterniond& q) { q.coeffs() = r.get<Eigen::Vector4d>(); }
};

/// A record that lists its fields (core/fields.hpp: ObjectSample, FingertipFrame,
/// TranslationOutcome, GaitEpisode, or a user's own): every field, in the list's order. The
/// list is the record's, so a field added to it travels without a change here.
template <typename T>
struct Serializer<T, std::enable_if_t<has_fields_v<T>>> {
  static_assert(listsEveryField<T>(), "mpi::Serializer: T::fields() must list every member");
  static void write(ByteWriter& w, const T& value) {
    forEachField(value, [&](const char*, const auto& member) { w.put(member); });
  }
  static void read(ByteReader& r, T& value) {
    forEachField(value, [&](const char*, auto& member) { r.get(member); });
  }
};

template <>
struct Serializer<ObjectTrajectory> {
  static void write(ByteWriter& w, const ObjectTrajectory& t) {
    w.put(static_cast<std::uint64_t>(t.size()));
    for (const ObjectSample& s : t)
      w.put(s);
  }
  /// Rebuilt through push_back(), which checks every sample again.
  static void read(ByteReader& r, ObjectTrajectory& t) {
    t.clear();
    const std::size_t n = r.count(1);
    t.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      t.push_back(r.get<ObjectSample>());
  }
};

/// 64-bit FNV-1a of a byte range: the fingerprint ranks compare to agree on a job list (not a
/// cryptographic hash; it detects honest disagreement, not an adversary).
inline std::uint64_t fnv1a(const unsigned char* data, std::size_t size,
                           std::uint64_t hash = 14695981039346656037ull) {
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= data[i];
    hash *= 1099511628211ull;
  }
  return hash;
}

/// The fingerprint of everything written to @p w.
inline std::uint64_t fingerprint(const ByteWriter& w) {
  return fnv1a(w.buffer().data(), w.buffer().size());
}

}  // namespace deltaarray::mpi
