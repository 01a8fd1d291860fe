#pragma once
/// @file
/// Not API. Lane-wise loops over arrays of doubles in Eigen's SIMD packets, for hot loops that
/// one Eigen expression per array would split into many passes (the controller tick, the
/// workspace's batched clamp).
///
/// The packet is Eigen's for the translation unit's instruction set (two doubles with SSE2,
/// four with AVX, eight with AVX-512; one, a plain double, with EIGEN_DONT_VECTORIZE), so the
/// library itself needs no ISA flag. It uses Eigen's packet primitives (ploadu, pstoreu,
/// pset1, pabs, padd, psub, pmul, pdiv, pmin, pmax, psqrt and pnegate (but see psqrt() and
/// pnegate() below), pselect, por, pxor, pcmp_lt_or_nan, predux_any), which are Eigen::internal
/// but the ones Eigen's own evaluators are built on, present since Eigen 3.3 (predux_any since
/// 3.4). Each primitive is the correctly rounded IEEE operation, so a lane computes the same
/// bits as the scalar code it replaces, written in the same order, the sign of a zero
/// included; pmin and pmax return the same values as std::min and std::max for non-NaN
/// operands. (Unless the compiler contracts a multiply and an add into one
/// FMA, which g++ does by default where the ISA has FMA, e.g. with -march=native: then either
/// code may be contracted, at the compiler's choice, and they agree to a few ulp.)

#include <cstdint>
#include <cstring>
#include <type_traits>

#include <Eigen/Core>

namespace deltaarray::detail::simd {

/// The SIMD packet of doubles.
using Packet = Eigen::internal::packet_traits<double>::type;
/// Doubles per packet.
/// (sizeof, not unpacket_traits: g++ warns that a template argument drops the vector type's
/// attributes.)
inline constexpr int kWidth = static_cast<int>(sizeof(Packet) / sizeof(double));

/// Loads a lane type @p T (Packet or double) from @p p (any alignment).
template <typename T>
inline T load(const double* p) {
  return Eigen::internal::ploadu<T>(p);
}
/// Stores @p x at @p p (any alignment).
template <typename T>
inline void store(double* p, const T& x) {
  Eigen::internal::pstoreu(p, x);
}
/// @p x in every lane.
template <typename T>
inline T set1(double x) {
  return Eigen::internal::pset1<T>(x);
}

using Eigen::internal::pabs;
using Eigen::internal::padd;
using Eigen::internal::pcmp_lt_or_nan;
using Eigen::internal::pdiv;
using Eigen::internal::pmax;
using Eigen::internal::pmin;
using Eigen::internal::pmul;
using Eigen::internal::por;
using Eigen::internal::pselect;
using Eigen::internal::psub;

/// The correctly rounded square root in every lane. (Eigen's psqrt for AVX-512 doubles is
/// rsqrt14 with two Newton steps under EIGEN_FAST_MATH, its default: a few ulp off.)
template <typename T>
inline T psqrt(const T& x) {
#if defined(EIGEN_VECTORIZE_AVX512) && EIGEN_FAST_MATH
  if constexpr (sizeof(T) == sizeof(Eigen::internal::Packet8d)) return _mm512_sqrt_pd(x);
#endif
  return Eigen::internal::psqrt(x);
}

/// -x in every lane, as the scalar -x: the sign bit flipped, so -(+0) is -0. (Eigen 3.4's
/// pnegate is 0 - x for AVX and AVX-512 packets, which gives +0 there: issue 25.)
template <typename T>
inline T pnegate(const T& x) {
  if constexpr (std::is_same_v<T, double>) {
    return -x;
  } else {
    return Eigen::internal::pxor(x, Eigen::internal::pset1<T>(-0.0));
  }
}

/// A double whose bits are all set: the lane mask pselect() takes for "true".
inline double allOnes() {
  const std::uint64_t bits = ~std::uint64_t{0};
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

/// Whether any lane of any of @p body's masks is set, for the loop of forEachLane(): @p body(T{},
/// k) does its work and returns a pcmp mask (of type T) of the lanes at k. The masks are or-ed
/// into locals whose address is never taken, so they stay in registers although the body
/// stores through double pointers (which may alias a packet: its type is declared may_alias).
template <typename Body>
EIGEN_ALWAYS_INLINE bool anyLane(int n, Body&& body) {
  Packet packet = Eigen::internal::pzero(Packet());
  double scalar = 0.0;
  int k = 0;
  if constexpr (kWidth > 1) {
    for (; k + 2 * kWidth <= n; k += 2 * kWidth) {
      packet = por(packet, body(Packet{}, k));
      packet = por(packet, body(Packet{}, k + kWidth));
    }
    for (; k + kWidth <= n; k += kWidth)
      packet = por(packet, body(Packet{}, k));
  }
  for (; k < n; ++k)
    scalar = por(scalar, body(double{}, k));
  return Eigen::internal::predux_any(packet) || Eigen::internal::predux_any(scalar);
}

/// (anyLane() and forEachLane() are always inlined: out of line, every variable the body
/// captures by reference would be loaded again after each of its stores.)
///
/// Calls @p body(T{}, k) for k = 0, kWidth, 2 kWidth, ... with T = Packet while a whole packet
/// fits in [0, n), then with T = double for each remaining k: one generic lambda is both the
/// vector loop and its scalar tail. Two packets per iteration: the compilers we use do not
/// unroll these loops, and their bodies are short enough for the loop's own instructions to
/// count (measured with callgrind, docs/core.md).
template <typename Body>
EIGEN_ALWAYS_INLINE void forEachLane(int n, Body&& body) {
  int k = 0;
  if constexpr (kWidth > 1) {
    for (; k + 2 * kWidth <= n; k += 2 * kWidth) {
      body(Packet{}, k);
      body(Packet{}, k + kWidth);
    }
    for (; k + kWidth <= n; k += kWidth)
      body(Packet{}, k);
  }
  for (; k < n; ++k)
    body(double{}, k);
}

}  // namespace deltaarray::detail::simd
