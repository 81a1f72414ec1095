/// @file
/// Images as the vision front end sees them: a non-owning view over 8-bit
/// interleaved RGB or BGR, or grey pixels (a camera buffer or a `cv::Mat`'s data, wrapped
/// without a copy), and a small owning image for files and the renderer.
///
/// Pixel convention (docs/conventions.md, "Pixels"), used everywhere: the centre of the top-left
/// pixel is (u, v) = (0, 0), u grows to the right along a row, v grows down; pixel (u, v)
/// covers [u − ½, u + ½] × [v − ½, v + ½]. It is OpenCV's and the camera model's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "parallax/core/types.hpp"

namespace parallax::vision {

/// The byte layout of one pixel.
enum class PixelFormat : std::uint8_t {
  gray8,  ///< one byte
  rgb8,   ///< three bytes, red first
  bgr8,   ///< three bytes, blue first (OpenCV's default order)
};

/// Bytes per pixel of `f`.
constexpr int channels(PixelFormat f) noexcept { return f == PixelFormat::gray8 ? 1 : 3; }

constexpr const char* to_string(PixelFormat f) noexcept {
  return f == PixelFormat::gray8 ? "gray8" : (f == PixelFormat::rgb8 ? "rgb8" : "bgr8");
}

/// A non-owning view of `height` rows of `width` pixels, row v starting at
/// `data + v · stride`. The viewed memory must outlive the view and is never written.
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;  ///< bytes from the start of one row to the next (≥ width · channels)
  PixelFormat format = PixelFormat::rgb8;

  /// A view of tightly packed rows (stride = width · channels).
  static ImageView packed(const std::uint8_t* data, int width, int height,
                          PixelFormat format) noexcept {
    return ImageView{data, width, height, static_cast<std::ptrdiff_t>(width) * channels(format),
                     format};
  }

  /// ok, or invalid_argument: no data, a size ≤ 0, a stride shorter than a row, or an unknown
  /// format.
  Status check() const noexcept {
    if (data == nullptr || width <= 0 || height <= 0) return Status::invalid_argument;
    if (format != PixelFormat::gray8 && format != PixelFormat::rgb8 && format != PixelFormat::bgr8)
      return Status::invalid_argument;
    if (stride < static_cast<std::ptrdiff_t>(width) * channels(format))
      return Status::invalid_argument;
    return Status::ok;
  }

  const std::uint8_t* row(int v) const noexcept {
    return data + static_cast<std::ptrdiff_t>(v) * stride;
  }
};

/// An owning, tightly packed image (files, the renderer). Not for the per-frame path: it
/// allocates when created or resized.
struct Image {
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::rgb8;
  std::vector<std::uint8_t> pixels;  ///< width · height · channels bytes, row after row

  Image() = default;
  Image(int w, int h, PixelFormat f, std::uint8_t fill = 0)
      : width(w),
        height(h),
        format(f),
        pixels(static_cast<std::size_t>(w > 0 ? w : 0) * static_cast<std::size_t>(h > 0 ? h : 0) *
                   static_cast<std::size_t>(channels(f)),
               fill) {}

  ImageView view() const noexcept {
    return ImageView::packed(pixels.data(), width, height, format);
  }
  std::uint8_t* row(int v) noexcept {
    return pixels.data() +
           static_cast<std::size_t>(v) * static_cast<std::size_t>(width) * channels(format);
  }
};

}  // namespace parallax::vision
