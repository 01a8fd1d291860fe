#pragma once
/// @file
/// Saving and loading networks and standardisers in a small, versioned text format.
///
/// Format (version 1), whitespace-separated tokens, one item per line when written:
///
///     deltaarray-nn 1                      magic and format version
///     input C H W                          the network's input shape
///     layers L                             number of layers, then one line per layer:
///     dense C H W OUT                        fully connected, input shape, outputs
///     activation NAME C H W                  NAME in identity | relu | tanh
///     reshape C H W C' H' W'                 input shape, output shape
///     transpose_conv CIN H W COUT K S        input shape, output channels, kernel, stride
///     parameters P                         P values (all layers, in order), one per line
///     ...                                  written with 17 significant digits, so a
///     end                                  save/load round trip is bit-identical
///
/// A standardiser is the block `standardizer N`, N means, N standard deviations. Loading
/// checks every token: a wrong magic, a newer version, an unknown layer, inconsistent
/// shapes, a parameter count that does not match the layers, a truncated file or a
/// non-finite number gives deltaarray::invalid_argument saying what and where.
///
/// Sizes in a file are bounded before anything is allocated: every extent and every shape
/// in a file has at most kMaxFileShapeSize (2^24) features, each layer at most
/// kMaxLayerParameters parameters, and a declared count of values (parameters, standardiser
/// entries) must fit in what is left of a seekable input (every value takes at least two
/// characters). Values are stored as they are read, so even a stream that cannot tell its
/// length never makes the loader allocate much more than the input it actually holds.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "deltaarray/core/compiled_lib.hpp"
#include "deltaarray/core/error.hpp"
#include "deltaarray/core/text_file.hpp"
#include "deltaarray/learning/nn/activation.hpp"
#include "deltaarray/learning/nn/dense.hpp"
#include "deltaarray/learning/nn/reshape.hpp"
#include "deltaarray/learning/nn/sequential.hpp"
#include "deltaarray/learning/nn/standardizer.hpp"
#include "deltaarray/learning/nn/transpose_conv.hpp"

namespace deltaarray::nn {

/// Version of the model file format written by save().
inline constexpr int kModelFormatVersion = 1;
/// Largest extent, and largest number of features C H W, of a shape in a model file (2^24).
inline constexpr long kMaxFileShapeSize = 1L << 24;

namespace detail {

/// Token reader that names the item it expected when the input ends or is malformed.
class TokenReader {
 public:
  TokenReader(std::istream& is, const char* where) : is_(is), where_(where) {}

  std::string token(const char* what);
  void expect(const char* word);
  long integer(const char* what, long lo, long hi);
  double real(const char* what, long index);
  Shape shape(const char* what);
  /// Requires that @p count values of at least two characters each ("0" and a separator)
  /// fit in the rest of the input, when the stream can tell (a seekable one); a declared
  /// count is checked this way before anything is allocated for it.
  void checkFits(long count, const char* what);
  /// @p count finite numbers, stored as they are read (no allocation ahead of the input).
  Eigen::VectorXd reals(long count, const char* what);

 private:
  // Characters left after the read position, or -1 when the stream cannot tell.
  std::streamoff remaining();

  std::istream& is_;
  const char* where_;
};

void writeReal(std::ostream& os, double v);

std::unique_ptr<Layer> readLayer(TokenReader& in, const Shape& expectedInput);

}  // namespace detail

/// Writes @p net in the format of io.hpp.
/// @throws invalid_argument if the stream fails.
void save(std::ostream& os, const Sequential& net);

/// Reads a network written by save().
///
/// The layers are built (they hold no storage) and their parameter count checked against the
/// declared one and the rest of the input before the network allocates its parameters.
/// @throws invalid_argument on any malformed, inconsistent, oversized or truncated input.
Sequential loadSequential(std::istream& is);

/// Writes @p s as a `standardizer` block. @throws invalid_argument if the stream fails.
void save(std::ostream& os, const Standardizer& s);

/// Reads a `standardizer` block. @throws invalid_argument on malformed or truncated input.
Standardizer loadStandardizer(std::istream& is);

/// Saves @p net to the file @p path, all or nothing (writeFileAtomically(), core/text_file.hpp).
/// @throws io_error "saveFile: cannot write PATH: reason" if the file cannot be written;
///   @p path is then as it was.
void saveFile(const std::string& path, const Sequential& net);

/// Loads a network from the file @p path.
/// @throws invalid_argument if the file cannot be opened or is malformed.
Sequential loadSequentialFile(const std::string& path);

// Definitions: inline in the header-only mode, compiled once into
// deltaarray::compiled in the compiled mode (core/compiled_lib.hpp).
#if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
DELTAARRAY_INLINE std::string detail::TokenReader::token(const char* what) {
  std::string t;
  DELTAARRAY_CHECK(static_cast<bool>(is_ >> t),
                   where_ << ": unexpected end of input (truncated file?) while reading " << what);
  return t;
}

DELTAARRAY_INLINE void detail::TokenReader::expect(const char* word) {
  const std::string t = token(word);
  DELTAARRAY_CHECK(t == word, where_ << ": expected '" << word << "', got '" << t << "'");
}

DELTAARRAY_INLINE long detail::TokenReader::integer(const char* what, long lo, long hi) {
  const std::string t = token(what);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(t.c_str(), &end, 10);
  DELTAARRAY_CHECK(errno == 0 && end != t.c_str() && *end == '\0' && v >= lo && v <= hi,
                   where_ << ": " << what << " must be an integer in [" << lo << ", " << hi
                          << "], got '" << t << "'");
  return v;
}

DELTAARRAY_INLINE double detail::TokenReader::real(const char* what, long index) {
  std::string t;
  DELTAARRAY_CHECK(static_cast<bool>(is_ >> t),
                   where_ << ": unexpected end of input (truncated file?) while reading " << what
                          << ' ' << index);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  DELTAARRAY_CHECK(
      end != t.c_str() && *end == '\0' && std::isfinite(v),
      where_ << ": " << what << ' ' << index << " must be a finite number, got '" << t << "'");
  return v;
}

DELTAARRAY_INLINE Shape detail::TokenReader::shape(const char* what) {
  Shape s;
  s.channels = integer(what, 1, kMaxFileShapeSize);
  s.height = integer(what, 1, kMaxFileShapeSize);
  s.width = integer(what, 1, kMaxFileShapeSize);
  DELTAARRAY_CHECK(
      productAtMost(productAtMost(s.channels, s.height, kMaxFileShapeSize), s.width,
                    kMaxFileShapeSize) >= 0,
      where_ << ": " << what << " " << s << " has more than " << kMaxFileShapeSize << " features");
  return s;
}

DELTAARRAY_INLINE void detail::TokenReader::checkFits(long count, const char* what) {
  const std::streamoff left = remaining();
  DELTAARRAY_CHECK(left < 0 || count <= left / 2 + 1,
                   where_ << ": " << count << ' ' << what << " values are declared but only "
                          << left << " characters remain (truncated or corrupt file?)");
}

DELTAARRAY_INLINE Eigen::VectorXd detail::TokenReader::reals(long count, const char* what) {
  checkFits(count, what);
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(std::min(count, 1L << 16)));
  for (long i = 0; i < count; ++i)
    v.push_back(real(what, i));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

DELTAARRAY_INLINE std::streamoff detail::TokenReader::remaining() {
  if (!is_) return -1;
  const std::istream::pos_type here = is_.tellg();
  if (here == std::istream::pos_type(-1)) return -1;
  is_.seekg(0, std::ios_base::end);
  const std::istream::pos_type end = is_.tellg();
  is_.clear();
  is_.seekg(here);
  if (end == std::istream::pos_type(-1) || !is_) {
    is_.clear();
    return -1;
  }
  return static_cast<std::streamoff>(end - here);
}

DELTAARRAY_INLINE void detail::writeReal(std::ostream& os, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  os << buf << '\n';
}

DELTAARRAY_INLINE std::unique_ptr<Layer> detail::readLayer(TokenReader& in,
                                                           const Shape& expectedInput) {
  const std::string kind = in.token("layer kind");
  std::unique_ptr<Layer> layer;
  if (kind == "dense") {
    const Shape s = in.shape("dense input shape");
    layer = std::make_unique<Dense>(s, in.integer("dense outputs", 1, kMaxFileShapeSize));
  } else if (kind == "activation") {
    const ActivationKind fn = activationFromName(in.token("activation name"));
    layer = std::make_unique<Activation>(in.shape("activation shape"), fn);
  } else if (kind == "reshape") {
    const Shape a = in.shape("reshape input shape");
    layer = std::make_unique<Reshape>(a, in.shape("reshape output shape"));
  } else if (kind == "transpose_conv") {
    const Shape s = in.shape("transpose_conv input shape");
    const long cout = in.integer("transpose_conv output channels", 1, kMaxFileShapeSize);
    const long k = in.integer("transpose_conv kernel", 1, 1L << 12);
    layer = std::make_unique<TransposeConv2d>(s, cout, k,
                                              in.integer("transpose_conv stride", 1, 1L << 12));
  } else {
    DELTAARRAY_CHECK(false, "loadSequential: unknown layer kind '"
                                << kind
                                << "' (expected dense, activation, reshape or "
                                   "transpose_conv)");
  }
  DELTAARRAY_CHECK(layer->inputShape() == expectedInput,
                   "loadSequential: layer '" << kind << "' expects input " << layer->inputShape()
                                             << " but the previous layer gives " << expectedInput);
  DELTAARRAY_CHECK(layer->outputShape().size() <= kMaxFileShapeSize,
                   "loadSequential: layer '" << kind << "' outputs " << layer->outputShape()
                                             << ", more than " << kMaxFileShapeSize << " features");
  return layer;
}

DELTAARRAY_INLINE void save(std::ostream& os, const Sequential& net) {
  os << "deltaarray-nn " << kModelFormatVersion << '\n';
  const Shape in = net.inputShape();
  os << "input " << in.channels << ' ' << in.height << ' ' << in.width << '\n';
  os << "layers " << net.layerCount() << '\n';
  for (std::size_t i = 0; i < net.layerCount(); ++i) {
    net.layer(i).writeConfig(os);
    os << '\n';
  }
  os << "parameters " << net.parameterCount() << '\n';
  for (Eigen::Index i = 0; i < net.parameterCount(); ++i)
    detail::writeReal(os, net.parameters()[i]);
  os << "end\n";
  DELTAARRAY_CHECK(static_cast<bool>(os), "save: writing the network failed");
}

DELTAARRAY_INLINE Sequential loadSequential(std::istream& is) {
  detail::TokenReader in(is, "loadSequential");
  in.expect("deltaarray-nn");
  const long version = in.integer("format version", 1, std::numeric_limits<long>::max());
  DELTAARRAY_CHECK(version == kModelFormatVersion, "loadSequential: format version "
                                                       << version << " is not supported (this "
                                                       << "build reads version "
                                                       << kModelFormatVersion << ")");
  in.expect("input");
  const Shape input = in.shape("input shape");
  in.expect("layers");
  const long layerCount = in.integer("layer count", 0, 1L << 16);
  std::vector<std::unique_ptr<Layer>> layers;
  Eigen::Index total = 0;  // <= 2^16 layers of <= kMaxLayerParameters each: no overflow
  for (long i = 0; i < layerCount; ++i) {
    layers.push_back(detail::readLayer(in, layers.empty() ? input : layers.back()->outputShape()));
    total += layers.back()->parameterCount();
  }
  in.expect("parameters");
  const long count = in.integer("parameter count", 0, std::numeric_limits<long>::max());
  DELTAARRAY_CHECK(count == total, "loadSequential: the layers have "
                                       << total << " parameters, the file lists " << count);
  const Eigen::VectorXd p = in.reals(count, "parameter");
  in.expect("end");
  Sequential net(input);
  for (auto& l : layers)
    net.add(std::move(l));
  net.setParameters(p);
  return net;
}

DELTAARRAY_INLINE void save(std::ostream& os, const Standardizer& s) {
  os << "standardizer " << s.features() << '\n';
  for (Eigen::Index i = 0; i < s.features(); ++i)
    detail::writeReal(os, s.mean()[i]);
  for (Eigen::Index i = 0; i < s.features(); ++i)
    detail::writeReal(os, s.stddev()[i]);
  DELTAARRAY_CHECK(static_cast<bool>(os), "save: writing the standardizer failed");
}

DELTAARRAY_INLINE Standardizer loadStandardizer(std::istream& is) {
  detail::TokenReader in(is, "loadStandardizer");
  in.expect("standardizer");
  const long n = in.integer("feature count", 1, kMaxFileShapeSize);
  in.checkFits(2 * n, "standardizer");
  const Eigen::VectorXd mean = in.reals(n, "mean");
  const Eigen::VectorXd sd = in.reals(n, "stddev");
  Standardizer s(n);
  s.set(mean, sd);
  return s;
}

DELTAARRAY_INLINE void saveFile(const std::string& path, const Sequential& net) {
  deltaarray::writeFileAtomically(
      path, [&net](std::ostream& os) { save(os, net); }, "saveFile");
}

DELTAARRAY_INLINE Sequential loadSequentialFile(const std::string& path) {
  std::ifstream is(path);
  DELTAARRAY_CHECK(static_cast<bool>(is), "loadSequentialFile: cannot open '" << path << "'");
  return loadSequential(is);
}
#endif

}  // namespace deltaarray::nn
