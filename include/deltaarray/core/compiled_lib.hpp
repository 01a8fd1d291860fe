#pragma once
/// @file
/// Header-only (the default) or compiled mode, as spdlog's SPDLOG_COMPILED_LIB.
///
/// Header-only: every definition is in the headers, `inline`; a program links
/// deltaarray::deltaarray and nothing else.
///
/// Compiled: a program built with `DELTAARRAY_COMPILED_LIB` defined (CMake: link
/// `deltaarray::compiled`, built with `-DDELTAARRAY_COMPILED_LIB=ON`, which defines the macro
/// for its users) sees only the declarations of the heavy non-template code (the neural
/// networks, their model files, REPS, ...), which src/*.cpp compiles once into the library:
/// a translation unit no longer parses their bodies nor instantiates the Eigen expressions in
/// them. Templates stay in the headers in both modes. docs/design.md "The test loop" has what
/// it saves.
///
/// Every translation unit of a program must use the same mode (the macro is a property of the
/// program, not of a file). A header's definitions of the non-template code sit in a section
///
///     #if !defined(DELTAARRAY_COMPILED_LIB) || defined(DELTAARRAY_COMPILING_LIB)
///     DELTAARRAY_INLINE double f(double x) { ... }
///     #endif
///
/// that the library's sources (which define DELTAARRAY_COMPILING_LIB too) compile once, out of
/// line. Declarations stay where they were, with their documentation.

/// `inline` in the header-only mode; nothing in the compiled mode, where the definitions are
/// compiled once into deltaarray::compiled.
#if defined(DELTAARRAY_COMPILED_LIB)
#define DELTAARRAY_INLINE
#else
#define DELTAARRAY_INLINE inline
#endif
