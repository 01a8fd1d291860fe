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

#include "deltaarray/core/error.hpp"
#include "deltaarray/learning/nn/activation.hpp"
#include "deltaarray/learning/nn/dense.hpp"
#include "deltaarray/learning/nn/reshape.hpp"
#include "deltaarray/learning/nn/sequential.hpp"
#include "deltaarray/learning/nn/standardizer.hpp"
#include "deltaarray/learning/nn/transpose_conv.hpp"

namespace deltaarray::nn {

/// Version of the model file format written by save().
inline constexpr int kModelFormatVersion = 1;

namespace detail {

/// Token reader that names the item it expected when the input ends or is malformed.
class TokenReader {
 public:
  TokenReader(std::istream& is, const char* where) : is_(is), where_(where) {}

  std::string token(const char* what) {
    std::string t;
    DELTAARRAY_CHECK(
        static_cast<bool>(is_ >> t),
        where_ << ": unexpected end of input (truncated file?) while reading " << what);
    return t;
  }
  void expect(const char* word) {
    const std::string t = token(word);
    DELTAARRAY_CHECK(t == word, where_ << ": expected '" << word << "', got '" << t << "'");
  }
  long integer(const char* what, long lo, long hi) {
    const std::string t = token(what);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(t.c_str(), &end, 10);
    DELTAARRAY_CHECK(errno == 0 && end != t.c_str() && *end == '\0' && v >= lo && v <= hi,
                     where_ << ": " << what << " must be an integer in [" << lo << ", " << hi
                            << "], got '" << t << "'");
    return v;
  }
  double real(const char* what, long index) {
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
  Shape shape(const char* what) {
    constexpr long kMax = 1L << 24;
    Shape s;
    s.channels = integer(what, 1, kMax);
    s.height = integer(what, 1, kMax);
    s.width = integer(what, 1, kMax);
    return s;
  }

 private:
  std::istream& is_;
  const char* where_;
};

inline void writeReal(std::ostream& os, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  os << buf << '\n';
}

inline std::unique_ptr<Layer> readLayer(TokenReader& in, const Shape& expectedInput) {
  const std::string kind = in.token("layer kind");
  std::unique_ptr<Layer> layer;
  if (kind == "dense") {
    const Shape s = in.shape("dense input shape");
    layer = std::make_unique<Dense>(s, in.integer("dense outputs", 1, 1L << 24));
  } else if (kind == "activation") {
    const ActivationKind fn = activationFromName(in.token("activation name"));
    layer = std::make_unique<Activation>(in.shape("activation shape"), fn);
  } else if (kind == "reshape") {
    const Shape a = in.shape("reshape input shape");
    layer = std::make_unique<Reshape>(a, in.shape("reshape output shape"));
  } else if (kind == "transpose_conv") {
    const Shape s = in.shape("transpose_conv input shape");
    const long cout = in.integer("transpose_conv output channels", 1, 1L << 24);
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
  return layer;
}

}  // namespace detail

/// Writes @p net in the format of io.hpp.
/// @throws invalid_argument if the stream fails.
inline void save(std::ostream& os, const Sequential& net) {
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

/// Reads a network written by save().
/// @throws invalid_argument on any malformed, inconsistent or truncated input.
inline Sequential loadSequential(std::istream& is) {
  detail::TokenReader in(is, "loadSequential");
  in.expect("deltaarray-nn");
  const long version = in.integer("format version", 1, std::numeric_limits<long>::max());
  DELTAARRAY_CHECK(version == kModelFormatVersion, "loadSequential: format version "
                                                       << version << " is not supported (this "
                                                       << "build reads version "
                                                       << kModelFormatVersion << ")");
  in.expect("input");
  Sequential net(in.shape("input shape"));
  in.expect("layers");
  const long layers = in.integer("layer count", 0, 1L << 16);
  for (long i = 0; i < layers; ++i)
    net.add(detail::readLayer(in, net.outputShape()));
  in.expect("parameters");
  const long count = in.integer("parameter count", 0, std::numeric_limits<long>::max());
  DELTAARRAY_CHECK(count == net.parameterCount(), "loadSequential: the layers have "
                                                      << net.parameterCount()
                                                      << " parameters, the file lists " << count);
  Eigen::VectorXd p(count);
  for (long i = 0; i < count; ++i)
    p[i] = in.real("parameter", i);
  in.expect("end");
  net.setParameters(p);
  return net;
}

/// Writes @p s as a `standardizer` block. @throws invalid_argument if the stream fails.
inline void save(std::ostream& os, const Standardizer& s) {
  os << "standardizer " << s.features() << '\n';
  for (Eigen::Index i = 0; i < s.features(); ++i)
    detail::writeReal(os, s.mean()[i]);
  for (Eigen::Index i = 0; i < s.features(); ++i)
    detail::writeReal(os, s.stddev()[i]);
  DELTAARRAY_CHECK(static_cast<bool>(os), "save: writing the standardizer failed");
}

/// Reads a `standardizer` block. @throws invalid_argument on malformed or truncated input.
inline Standardizer loadStandardizer(std::istream& is) {
  detail::TokenReader in(is, "loadStandardizer");
  in.expect("standardizer");
  const long n = in.integer("feature count", 1, 1L << 24);
  Eigen::VectorXd mean(n), sd(n);
  for (long i = 0; i < n; ++i)
    mean[i] = in.real("mean", i);
  for (long i = 0; i < n; ++i)
    sd[i] = in.real("stddev", i);
  Standardizer s(n);
  s.set(mean, sd);
  return s;
}

/// Saves @p net to the file @p path. @throws invalid_argument if the file cannot be written.
inline void saveFile(const std::string& path, const Sequential& net) {
  std::ofstream os(path);
  DELTAARRAY_CHECK(static_cast<bool>(os), "saveFile: cannot open '" << path << "' for writing");
  save(os, net);
}

/// Loads a network from the file @p path.
/// @throws invalid_argument if the file cannot be opened or is malformed.
inline Sequential loadSequentialFile(const std::string& path) {
  std::ifstream is(path);
  DELTAARRAY_CHECK(static_cast<bool>(is), "loadSequentialFile: cannot open '" << path << "'");
  return loadSequential(is);
}

}  // namespace deltaarray::nn
