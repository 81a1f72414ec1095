// The recordings fixture (tests/vision/recordings.py, run by ctest before the tests that
// read it): where it wrote, and the skip when it could not (no python3-opencv).
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#ifndef PARALLAX_RECORDINGS_DIR
#error "PARALLAX_RECORDINGS_DIR must name the recordings fixture's directory"
#endif

namespace ptest {

inline const std::string kRecordings = PARALLAX_RECORDINGS_DIR;

inline bool have_recordings() { return std::ifstream(kRecordings + "/frames.csv").good(); }

}  // namespace ptest

#define REQUIRE_RECORDINGS()     \
  if (!ptest::have_recordings()) \
  GTEST_SKIP() << "no recordings in " << ptest::kRecordings << " (python3-opencv not installed?)"
