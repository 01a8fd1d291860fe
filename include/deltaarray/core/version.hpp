#pragma once
/// @file
/// Library version.

#define DELTAARRAY_VERSION_MAJOR 0
#define DELTAARRAY_VERSION_MINOR 1
#define DELTAARRAY_VERSION_PATCH 0

namespace deltaarray {
inline constexpr const char* kVersion = "0.1.0";
}  // namespace deltaarray
