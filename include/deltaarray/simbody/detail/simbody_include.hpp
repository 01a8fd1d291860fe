#pragma once
/// @file
/// The one place where deltaarray includes Simbody's headers.
///
/// Simbody's headers change the layout of some inline classes with NDEBUG (for example
/// SimTK::CacheEntryInfo keeps extra version members unless NDEBUG is defined). A program
/// whose translation units see a different NDEBUG than the Simbody library was built with
/// breaks the one-definition rule and crashes inside realizeTopology(). The Debian/Ubuntu
/// simbody 3.7 packages are built *without* NDEBUG, so by default we include Simbody with
/// NDEBUG undefined and restore it afterwards (our own and Eigen's asserts keep following
/// the build type). Define DELTAARRAY_SIMBODY_BUILT_WITH_NDEBUG=1 for a Simbody built with
/// NDEBUG (e.g. a Release build from source). Include Simbody through this header only
/// (or through deltaarray/simbody/simbody.hpp), never directly before it.

#ifndef DELTAARRAY_SIMBODY_BUILT_WITH_NDEBUG
#define DELTAARRAY_SIMBODY_BUILT_WITH_NDEBUG 0
#endif

#if !DELTAARRAY_SIMBODY_BUILT_WITH_NDEBUG && defined(NDEBUG)
#define DELTAARRAY_SIMBODY_RESTORE_NDEBUG_
#undef NDEBUG
#elif DELTAARRAY_SIMBODY_BUILT_WITH_NDEBUG && !defined(NDEBUG)
#define DELTAARRAY_SIMBODY_UNSET_NDEBUG_
#define NDEBUG
#endif

#include <Simbody.h>

#ifdef DELTAARRAY_SIMBODY_RESTORE_NDEBUG_
#define NDEBUG
#undef DELTAARRAY_SIMBODY_RESTORE_NDEBUG_
#endif
#ifdef DELTAARRAY_SIMBODY_UNSET_NDEBUG_
#undef NDEBUG
#undef DELTAARRAY_SIMBODY_UNSET_NDEBUG_
#endif
// Re-arm assert() for the build type of the including translation unit.
#include <cassert>
