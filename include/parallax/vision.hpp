/// @file
/// Umbrella header of vision/: image views, PGM/PPM files, frame sources (recordings), stereo
/// pairing by time, marker colours and the
/// colour-marker detector, and the stereo marker pairs checked by triangulation
/// (depth/marker_pairs.hpp, the next floor up). Separate from `parallax/parallax.hpp`: a
/// program that gets its features over the wire does not compile the pixel code.
#pragma once

#include "parallax/depth/marker_pairs.hpp"
#include "parallax/vision/color.hpp"
#include "parallax/vision/frame_source.hpp"
#include "parallax/vision/image.hpp"
#include "parallax/vision/marker_file.hpp"
#include "parallax/vision/marker_set.hpp"
#include "parallax/vision/markers.hpp"
#include "parallax/vision/pnm.hpp"
#include "parallax/vision/stereo_pairing.hpp"
