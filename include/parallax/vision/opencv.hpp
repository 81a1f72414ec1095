/// @file
/// The optional OpenCV component (CMake target `parallax::opencv`, found where
/// OpenCV is installed, Debian: libopencv-dev): a zero-copy `ImageView` of a `cv::Mat`, and
/// image files of any format OpenCV reads and writes (PNG, JPEG, …). Not in any umbrella: a
/// program that includes it links OpenCV.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "parallax/vision/image.hpp"
#include "parallax/vision/pnm.hpp"

namespace parallax::vision {

/// A view of `m`'s pixels without a copy: CV_8UC3 as `bgr8` (OpenCV's channel order, unless
/// `rgb` says the Mat holds RGB), CV_8UC1 as `gray8`, with `m.step` as the stride. Any other
/// type, an empty Mat or a non-2-D one gives an empty view, which `check()` and the detector
/// refuse (`invalid_argument`). The Mat must outlive the view.
inline ImageView view_of(const cv::Mat& m, bool rgb = false) noexcept {
  ImageView v;
  if (m.empty() || m.dims != 2 || m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3))
    return v;
  v.data = m.data;
  v.width = m.cols;
  v.height = m.rows;
  v.stride = static_cast<std::ptrdiff_t>(m.step[0]);
  v.format = m.channels() == 1 ? PixelFormat::gray8 : (rgb ? PixelFormat::rgb8 : PixelFormat::bgr8);
  return v;
}

/// Reads any image OpenCV can decode (PNG, JPEG, PPM, …) as 8-bit RGB, or grey for a
/// one-channel file. Throws `ImageFileError` naming the file when it is missing or not an
/// image OpenCV reads; 16-bit and alpha channels are reduced to 8-bit RGB/grey by OpenCV.
inline Image read_image(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty())
    throw ImageFileError(
        path, "cannot be read as an image (missing, or a format OpenCV does not decode)");
  cv::Mat u8;
  if (m.depth() == CV_8U) {
    u8 = m;
  } else if (m.depth() == CV_16U) {
    m.convertTo(u8, CV_8U, 1.0 / 257);
  } else {
    throw ImageFileError(path, "has samples that are neither 8- nor 16-bit");
  }
  const int c = u8.channels();
  if (c != 1 && c != 3 && c != 4)
    throw ImageFileError(path, "has " + std::to_string(c) + " channels");
  Image out(u8.cols, u8.rows, c == 1 ? PixelFormat::gray8 : PixelFormat::rgb8);
  for (int v = 0; v < u8.rows; ++v) {
    const std::uint8_t* src = u8.ptr<std::uint8_t>(v);
    std::uint8_t* dst = out.row(v);
    for (int u = 0; u < u8.cols; ++u) {
      if (c == 1) {
        dst[u] = src[u];
      } else {  // BGR(A) → RGB
        dst[3 * u] = src[c * u + 2];
        dst[3 * u + 1] = src[c * u + 1];
        dst[3 * u + 2] = src[c * u];
      }
    }
  }
  return out;
}

/// Writes `img` in the format its extension names (PNG, JPEG, …), via OpenCV. Throws
/// `ImageFileError` for an invalid view or a file OpenCV cannot write.
inline void write_image(const std::string& path, const ImageView& img) {
  if (img.check() != Status::ok) throw ImageFileError(path, "invalid image view");
  cv::Mat m(img.height, img.width, img.format == PixelFormat::gray8 ? CV_8UC1 : CV_8UC3);
  for (int v = 0; v < img.height; ++v) {
    const std::uint8_t* src = img.row(v);
    std::uint8_t* dst = m.ptr<std::uint8_t>(v);
    for (int u = 0; u < img.width; ++u) {
      if (img.format == PixelFormat::gray8) {
        dst[u] = src[u];
      } else if (img.format == PixelFormat::bgr8) {
        for (int k = 0; k < 3; ++k) dst[3 * u + k] = src[3 * u + k];
      } else {
        dst[3 * u] = src[3 * u + 2];
        dst[3 * u + 1] = src[3 * u + 1];
        dst[3 * u + 2] = src[3 * u];
      }
    }
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw ImageFileError(path, std::string("cannot be written: ") + e.what());
  }
  if (!ok) throw ImageFileError(path, "cannot be written (unknown extension or no permission)");
}

}  // namespace parallax::vision
