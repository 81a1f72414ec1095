/// @file
/// numpy images for the detectors of the `parallax` Python module: an H × W × 3 uint8 array
/// (RGB, or BGR as cv2 gives) or an H × W grey one as a `vision::ImageView`, read in place
/// when each row's pixels are packed (a crop or a row step is fine: the row stride is
/// honoured) and copied once into a packed buffer otherwise; and the guard that refuses a
/// second call on one detector while the first runs without the GIL.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

#include "module.hpp"
#include "parallax/vision/image.hpp"

namespace parallax::python {

/// The view, and the packed copy it points into when one was needed (kept alive with it).
struct NumpyImage {
  py::array packed;
  vision::ImageView view;
};

/// TypeError for another dtype; ValueError naming the shape, the channels, the size or the
/// format otherwise.
inline NumpyImage numpy_image(const py::array& image, const std::string& format) {
  using vision::PixelFormat;
  if (image.dtype().kind() != 'u' || image.itemsize() != 1)
    throw py::type_error("parallax: the image must be a numpy uint8 array, got dtype " +
                         std::string(py::str(image.dtype())));
  const int nd = static_cast<int>(image.ndim());
  if (!(nd == 2 || (nd == 3 && image.shape(2) == 3)))
    throw py::value_error(
        "parallax: the image must be H x W x 3 (RGB or BGR) or H x W (grey), got " +
        std::to_string(nd) + " dimension(s)" +
        (nd == 3 ? " with " + std::to_string(image.shape(2)) + " channels" : std::string()));
  PixelFormat f = PixelFormat::gray8;
  if (nd == 3) {
    if (format == "rgb")
      f = PixelFormat::rgb8;
    else if (format == "bgr")
      f = PixelFormat::bgr8;
    else
      throw py::value_error("parallax: format must be 'rgb' or 'bgr', got '" + format + "'");
  }
  const int channels = nd == 3 ? 3 : 1;
  const py::ssize_t h = image.shape(0), w = image.shape(1);
  if (h <= 0 || w <= 0 || h > (1 << 15) || w > (1 << 15))
    throw py::value_error("parallax: the image size must be in [1, 32768], got " +
                          std::to_string(w) + " x " + std::to_string(h));
  NumpyImage out;
  const bool in_place = image.strides(1) == channels && (nd == 2 || image.strides(2) == 1) &&
                        image.strides(0) >= static_cast<py::ssize_t>(w) * channels;
  const std::uint8_t* data;
  py::ssize_t stride;
  if (in_place) {
    data = static_cast<const std::uint8_t*>(image.data());
    stride = image.strides(0);
  } else {
    out.packed =
        py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(image);
    data = static_cast<const std::uint8_t*>(out.packed.data());
    stride = static_cast<py::ssize_t>(w) * channels;
  }
  out.view = vision::ImageView{data, static_cast<int>(w), static_cast<int>(h), stride, f};
  return out;
}

/// Held while a detector runs without the GIL; RuntimeError if another thread's call on the
/// same detector is still running.
class OneCaller {
 public:
  OneCaller(std::atomic<bool>& busy, const char* what) : busy_(busy) {
    if (busy_.exchange(true))
      throw std::runtime_error(std::string("parallax: ") + what +
                               " is already running on this detector in another thread; use "
                               "one detector per thread");
  }
  ~OneCaller() { busy_ = false; }
  OneCaller(const OneCaller&) = delete;
  OneCaller& operator=(const OneCaller&) = delete;

 private:
  std::atomic<bool>& busy_;
};

}  // namespace parallax::python
