/// @file
/// Live cameras and recorded video through OpenCV's `cv::VideoCapture` (part of the optional
/// OpenCV component, `parallax::opencv`; not in any umbrella): `VideoSource::device` opens a
/// V4L2 camera (`/dev/video0`, a USB camera such as the thesis's Logitech C270) with the
/// pixel format, size and rate requested, and reports what the device granted;
/// `VideoSource::file` opens a recorded video, its capture times from a timestamp file or,
/// without one, from the video's own frame times. Both are `FrameSource`s
/// (vision/frame_source.hpp).
///
/// Capture time of a live frame: OpenCV's `CAP_PROP_POS_MSEC` on its V4L2 backend, which is
/// the driver's buffer timestamp (CLOCK_MONOTONIC for UVC cameras); when the backend gives
/// none (0 or less), the monotonic clock when the frame was read, later than the capture by
/// the driver's queue and the transfer. `VideoSource::driver_timestamps()` says which was used.
#pragma once

#include <sys/stat.h>
#include <time.h>

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>
#include <string>
#include <vector>

#include "parallax/vision/frame_source.hpp"
#include "parallax/vision/opencv.hpp"

namespace parallax::vision {

/// What to ask a live camera for; a field ≤ 0 (or an empty fourcc) leaves the device's own.
struct CaptureRequest {
  int width = 640;
  int height = 480;
  double fps = 30;
  std::string fourcc = "MJPG";  ///< the pixel format, e.g. MJPG or YUYV
};

/// What the device granted (read back after the request).
struct CaptureGranted {
  int width = 0, height = 0;
  double fps = 0;
  std::string fourcc;
};

/// `cv::VideoCapture` as a frame source. Frames come as 8-bit RGB `Image`s; the image's
/// buffer is reused from frame to frame of one size.
class VideoSource : public FrameSource {
 public:
  /// Opens the V4L2 device `path` (e.g. /dev/video0) with `request`. Throws `SourceError`
  /// naming the device when it does not exist or cannot be opened (busy, or not a capture
  /// device). An unsupported request is not an error here: `granted()` says what the device
  /// chose, and a device that then delivers nothing gives `failed` from `next`.
  static std::unique_ptr<VideoSource> device(const std::string& path,
                                             const CaptureRequest& request = {}) {
    std::unique_ptr<VideoSource> s(new VideoSource("v4l2:" + path, true));
    if (!exists(path)) throw SourceError(s->name_, "the device does not exist");
    if (!s->cap_.open(path, cv::CAP_V4L2))
      throw SourceError(s->name_,
                        "cannot be opened (busy, no permission, or not a V4L2 capture device)");
    if (request.fourcc.size() == 4)
      s->cap_.set(cv::CAP_PROP_FOURCC,
                  cv::VideoWriter::fourcc(request.fourcc[0], request.fourcc[1], request.fourcc[2],
                                          request.fourcc[3]));
    if (request.width > 0) s->cap_.set(cv::CAP_PROP_FRAME_WIDTH, request.width);
    if (request.height > 0) s->cap_.set(cv::CAP_PROP_FRAME_HEIGHT, request.height);
    if (request.fps > 0) s->cap_.set(cv::CAP_PROP_FPS, request.fps);
    s->read_granted();
    return s;
  }

  /// Opens the video file `path`. `timestamps`, if not empty, is a CSV of capture times with
  /// the header `#timestamp [ns]` and one time a line, one line a frame (times must not go
  /// back); without it a frame's time is the video's own (`CAP_PROP_POS_MSEC`, from 0).
  /// Throws `SourceError` naming the file when it cannot be opened or the timestamp file is
  /// bad (file, line and reason). A video that ends before its timestamp file gives `failed`.
  static std::unique_ptr<VideoSource> file(const std::string& path,
                                           const std::string& timestamps = "") {
    std::unique_ptr<VideoSource> s(new VideoSource("video:" + path, false));
    if (!exists(path)) throw SourceError(s->name_, "the file does not exist");
    // FFmpeg (it decodes what cv2.VideoWriter writes); any other backend only where OpenCV
    // has no FFmpeg, since probing them all (GStreamer, FireWire, gPhoto2, …) is slow and noisy.
    const int backend =
        cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
    if (!s->cap_.open(path, backend))
      throw SourceError(s->name_, "cannot be opened as a video (a format OpenCV does not decode)");
    if (!timestamps.empty()) s->times_ = read_timestamps(s->name_, timestamps);
    s->read_granted();
    return s;
  }

  SourceStatus next(Frame& out) override {
    if (done_ != SourceStatus::ok) return done_;
    if (!times_.empty() && index_ >= static_cast<long>(times_.size()))
      return done_ = SourceStatus::end_of_stream;
    if (!cap_.read(mat_) || mat_.empty()) {
      if (live_) {
        error_ =
            name_ + ": the camera stopped delivering frames (after " + std::to_string(index_) + ")";
        return done_ = SourceStatus::failed;
      }
      if (!times_.empty()) {
        error_ = name_ + ": the video ends at frame " + std::to_string(index_) +
                 " but its timestamp file lists " + std::to_string(times_.size());
        return done_ = SourceStatus::failed;
      }
      return done_ = SourceStatus::end_of_stream;
    }
    if (!to_rgb(mat_, out.image)) {
      error_ = name_ + ": frame " + std::to_string(index_) + " is not 8-bit grey or colour";
      return done_ = SourceStatus::failed;
    }
    if (!times_.empty()) {
      out.capture_ns = times_[static_cast<std::size_t>(index_)];
    } else {
      const double ms = cap_.get(cv::CAP_PROP_POS_MSEC);
      if (live_ && !(ms > 0)) {
        driver_timestamps_ = false;
        out.capture_ns = monotonic_ns();
      } else {
        out.capture_ns = static_cast<std::int64_t>(ms * 1e6);
      }
    }
    out.index = index_++;
    return SourceStatus::ok;
  }

  const std::string& name() const noexcept override { return name_; }
  const CaptureGranted& granted() const noexcept { return granted_; }
  /// Live: true while every frame's time came from the driver (see the file comment).
  bool driver_timestamps() const noexcept { return driver_timestamps_; }

 private:
  VideoSource(std::string name, bool live) : name_(std::move(name)), live_(live) {}

  static bool exists(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
  }
  static std::int64_t monotonic_ns() noexcept {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  }

  void read_granted() {
    granted_.width = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH));
    granted_.height = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT));
    granted_.fps = cap_.get(cv::CAP_PROP_FPS);
    const auto code = static_cast<unsigned>(cap_.get(cv::CAP_PROP_FOURCC));
    granted_.fourcc.clear();
    for (int i = 0; i < 4; ++i) {
      const char c = static_cast<char>((code >> (8 * i)) & 0xFF);
      if (c >= 32 && c < 127) granted_.fourcc += c;
    }
  }

  static std::vector<std::int64_t> read_timestamps(const std::string& source,
                                                   const std::string& path) {
    std::vector<std::int64_t> t;
    detail::for_each_timestamp_row(
        source, path, "#timestamp [ns]", [&](const std::string& where, const std::string& line) {
          const std::int64_t ns = detail::timestamp_ns(source, where, line);
          if (!t.empty() && ns < t.back())
            throw SourceError(source, where + ": the time goes back");
          t.push_back(ns);
        });
    if (t.empty()) throw SourceError(source, path + " lists no frame");
    return t;
  }

  /// `m` (BGR, BGRA or grey, 8-bit) into `img` as RGB, reusing its buffer.
  static bool to_rgb(const cv::Mat& m, Image& img) {
    if (m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3 && m.channels() != 4))
      return false;
    const std::size_t bytes =
        static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows) * 3;
    img.width = m.cols;
    img.height = m.rows;
    img.format = PixelFormat::rgb8;
    if (img.pixels.size() != bytes) img.pixels.resize(bytes);
    const int c = m.channels();
    for (int v = 0; v < m.rows; ++v) {
      const std::uint8_t* src = m.ptr<std::uint8_t>(v);
      std::uint8_t* dst = img.row(v);
      for (int u = 0; u < m.cols; ++u) {
        if (c == 1) {
          dst[3 * u] = dst[3 * u + 1] = dst[3 * u + 2] = src[u];
        } else {
          dst[3 * u] = src[c * u + 2];
          dst[3 * u + 1] = src[c * u + 1];
          dst[3 * u + 2] = src[c * u];
        }
      }
    }
    return true;
  }

  std::string name_;
  bool live_;
  cv::VideoCapture cap_;
  cv::Mat mat_;
  std::vector<std::int64_t> times_;
  CaptureGranted granted_;
  long index_ = 0;
  bool driver_timestamps_ = true;
  SourceStatus done_ = SourceStatus::ok;
};

}  // namespace parallax::vision
