#!/usr/bin/env bash
# Quick start, command 2: installs what is missing, builds everything (Release) and runs the
# whole test suite with ctest. .ci/run calls this command verbatim.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
parallax_require_packages "${PARALLAX_BUILD_PACKAGES[@]}"
# python3-pil writes the images of another tool that the vision tests read; without
# it those tests skip.
parallax_require_packages python3-pil ||
  echo "parallax: python3-pil could not be installed; the PIL image tests will be skipped" >&2
# The calibration-file component needs yaml-cpp; python3-opencv writes the files of
# OpenCV's own FileStorage that its tests read. Without them those parts are skipped.
parallax_require_packages libyaml-cpp-dev ||
  echo "parallax: libyaml-cpp-dev could not be installed; parallax::calib and its tests are skipped" >&2
# urdfdom reads URDF robots (parallax::urdf); python3-numpy computes their kinematics
# independently for the tests.
parallax_require_packages liburdfdom-dev python3-numpy ||
  echo "parallax: liburdfdom-dev could not be installed; parallax::urdf and its tests are skipped" >&2
# The AprilTag library (parallax::apriltag); python3-apriltag detects the test tags too.
parallax_require_packages libapriltag-dev python3-apriltag ||
  echo "parallax: libapriltag-dev could not be installed; parallax::apriltag and its tests are skipped" >&2
# Cyclone DDS and its IDL compiler (parallax::ros2: ROS 2 topics over DDS).
parallax_require_packages cyclonedds-dev cyclonedds-tools ||
  echo "parallax: cyclonedds-dev could not be installed; parallax::ros2 and its tests are skipped" >&2
parallax_require_packages python3-opencv ||
  echo "parallax: python3-opencv could not be installed; the tests on OpenCV-written files will be skipped" >&2
# python3-matplotlib draws the catch figures (example_plot_catch).
parallax_require_packages python3-matplotlib ||
  echo "parallax: python3-matplotlib could not be installed; the figure test will be skipped" >&2
# pybind11 and the Python headers: the Python module (parallax); python3-pytest runs its tests.
parallax_require_packages pybind11-dev python3-dev python3-pytest python3-numpy ||
  echo "parallax: pybind11-dev could not be installed; the Python module and its tests are skipped" >&2
# dpkg-dev's dpkg-shlibdeps gives the .deb (consumer_deb) the shared libraries its programs link.
parallax_require_packages dpkg-dev ||
  echo "parallax: dpkg-dev could not be installed; the .deb will not depend on its programs' libraries" >&2
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=Release
cmake --build build/test -j "$(nproc)"
ctest --test-dir build/test --output-on-failure -j "$(nproc)"
