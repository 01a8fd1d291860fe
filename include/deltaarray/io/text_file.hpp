#pragma once
/// @file
/// The library's all-or-nothing file writers under their io:: names. They are defined in
/// core/text_file.hpp, below every module that writes files (sim/ and learning/ must not include
/// io/, docs/design.md "Layers").

#include "deltaarray/core/text_file.hpp"

namespace deltaarray::io {

using deltaarray::writeFileAtomically;
using deltaarray::writeText;
using deltaarray::writeTextAtomically;

}  // namespace deltaarray::io
