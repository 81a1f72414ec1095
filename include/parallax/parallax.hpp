/// @file
/// Umbrella header: includes every public Parallax header.
#pragma once

#include "parallax/core/types.hpp"
#include "parallax/core/twist.hpp"
#include "parallax/core/pinv.hpp"
#include "parallax/camera/distortion.hpp"
#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"
#include "parallax/depth/fixed.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/interaction/point.hpp"
#include "parallax/interaction/stereo.hpp"
#include "parallax/interaction/choice.hpp"
#include "parallax/predict/filter.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ekf.hpp"
#include "parallax/predict/ukf.hpp"
#include "parallax/predict/feature_bank.hpp"
#include "parallax/robot/serial_chain.hpp"
#include "parallax/robot/denso_vp6242.hpp"
