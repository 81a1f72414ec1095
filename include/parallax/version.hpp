/// @file
/// The library's version. This header is the one source of it: the top-level CMakeLists.txt
/// reads these three numbers into `project(parallax VERSION …)`, so the CMake package, the
/// pkg-config file and these macros cannot disagree (tests/consumer checks it).
#pragma once

#define PARALLAX_VERSION_MAJOR 0
#define PARALLAX_VERSION_MINOR 2
#define PARALLAX_VERSION_PATCH 0
/// "MAJOR.MINOR.PATCH"
#define PARALLAX_VERSION_STRING "0.2.0"
/// MAJOR · 10000 + MINOR · 100 + PATCH, for `#if PARALLAX_VERSION >= 100`.
#define PARALLAX_VERSION \
  (PARALLAX_VERSION_MAJOR * 10000 + PARALLAX_VERSION_MINOR * 100 + PARALLAX_VERSION_PATCH)
