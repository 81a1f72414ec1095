/// @file
/// Parallax's values as ROS 2 samples and back, for the cyclic path: samples that own fixed
/// storage (filled `noexcept`, no allocation), and checks of received samples that refuse a
/// malformed one whole, naming what was wrong (docs/ros2.md).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/camera/pinhole.hpp"
#include "parallax/core/types.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/ros2/messages.hpp"
#include "parallax/vision/image.hpp"

namespace parallax::ros2 {

/// A `geometry_msgs/TwistStamped` of the servo's twist: linear = v.head<3>() [m/s],
/// angular = v.tail<3>() [rad/s], in the frame named at construction (the sensor frame).
class TwistStampedSample {
 public:
  explicit TwistStampedSample(std::string frame_id) : frame_(std::move(frame_id)) {
    msg_.header.frame_id = frame_.data();
  }
  TwistStampedSample(const TwistStampedSample&) = delete;
  TwistStampedSample& operator=(const TwistStampedSample&) = delete;

  /// The twist, stamped `stamp_ns` (the capture time of the features it was computed from).
  void set(const Twist<double>& v, std::int64_t stamp_ns) noexcept {
    msg_.header.stamp = to_time(stamp_ns);
    msg_.twist.linear = {v(0), v(1), v(2)};
    msg_.twist.angular = {v(3), v(4), v(5)};
  }
  const msg::TwistStamped& msg() const noexcept { return msg_; }

 private:
  std::string frame_;
  msg::TwistStamped msg_{};
};

/// The twist of a `TwistStamped` (linear, then angular).
inline Twist<double> twist_of(const msg::TwistStamped& m) noexcept {
  Twist<double> v;
  v << m.twist.linear.x, m.twist.linear.y, m.twist.linear.z, m.twist.angular.x, m.twist.angular.y,
      m.twist.angular.z;
  return v;
}

/// Why a received sample was refused: `Status::ok` with `what` null, or a status and a
/// static description of the first problem found.
struct SampleCheck {
  Status status = Status::ok;
  const char* what = nullptr;
  constexpr bool ok() const noexcept { return status == Status::ok; }
};

/// A `parallax_msgs/StereoPixels` with storage for `io::framed::kMaxPoints` points: the
/// features the vision process sends, as on the UDP link (`io::framed::StereoPixels`).
class StereoPixelsSample {
 public:
  explicit StereoPixelsSample(std::string frame_id) : frame_(std::move(frame_id)) {
    msg_.header.frame_id = frame_.data();
    msg_.pixels = {static_cast<std::uint32_t>(pixels_.size()), 0, pixels_.data(), false};
    msg_.left_valid = {static_cast<std::uint32_t>(left_.size()), 0, left_.data(), false};
    msg_.right_valid = {static_cast<std::uint32_t>(right_.size()), 0, right_.data(), false};
  }
  StereoPixelsSample(const StereoPixelsSample&) = delete;
  StereoPixelsSample& operator=(const StereoPixelsSample&) = delete;

  /// The sample of `f`: stamp = f.capture_ns, frame_number = f.sequence, its `count` points
  /// (at most kMaxPoints; more are cut). The wire struct's send time has no field here: DDS
  /// gives every sample its writer's source timestamp.
  void set(const io::framed::StereoPixels& f) noexcept {
    const std::uint32_t n = f.count < io::framed::kMaxPoints ? f.count : io::framed::kMaxPoints;
    msg_.header.stamp = to_time(static_cast<std::int64_t>(f.capture_ns));
    msg_.frame_number = f.sequence;
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t c = 0; c < 4; ++c) pixels_[4 * i + c] = f.px[i][c];
      left_[i] = f.left_valid[i];
      right_[i] = f.right_valid[i];
    }
    msg_.pixels._length = 4 * n;
    msg_.left_valid._length = n;
    msg_.right_valid._length = n;
  }
  const msg::StereoPixels& msg() const noexcept { return msg_; }

 private:
  std::string frame_;
  std::array<double, 4 * io::framed::kMaxPoints> pixels_{};
  std::array<bool, io::framed::kMaxPoints> left_{}, right_{};
  msg::StereoPixels msg_{};
};

/// A received `StereoPixels` as the wire struct, checked whole first: left_valid and
/// right_valid have one entry per point, pixels four, at most kMaxPoints points, every pixel
/// of a valid point finite, the stamp not before the epoch. On any problem `out` is left as
/// it was and the check names the problem. `out.timestamp_ns` (the UDP link's send time) is
/// set to 0: over DDS the send time is the sample's source timestamp (`Reader::source_ns`).
inline SampleCheck stereo_pixels_from(const msg::StereoPixels& m,
                                      io::framed::StereoPixels& out) noexcept {
  const std::uint32_t n = m.left_valid._length;
  if (m.right_valid._length != n)
    return {Status::invalid_argument, "right_valid and left_valid differ in length"};
  if (m.pixels._length != 4 * static_cast<std::uint64_t>(n))
    return {Status::invalid_argument, "pixels is not 4 values per point"};
  if (n > io::framed::kMaxPoints) return {Status::invalid_argument, "more than 32 points"};
  if ((n > 0 && (m.pixels._buffer == nullptr || m.left_valid._buffer == nullptr ||
                 m.right_valid._buffer == nullptr)))
    return {Status::invalid_argument, "a sequence without its buffer"};
  if (m.header.stamp.sec < 0) return {Status::invalid_argument, "stamp before the epoch"};
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!m.left_valid._buffer[i] && !m.right_valid._buffer[i]) continue;
    for (std::uint32_t c = 0; c < 4; ++c)
      if (!std::isfinite(m.pixels._buffer[4 * i + c]))
        return {Status::non_finite_input, "a non-finite pixel of a valid point"};
  }
  out.sequence = m.frame_number;
  out.capture_ns = static_cast<std::uint64_t>(to_ns(m.header.stamp));
  out.timestamp_ns = 0;
  out.count = n;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t c = 0; c < 4; ++c) out.px[i][c] = m.pixels._buffer[4 * i + c];
    out.left_valid[i] = m.left_valid._buffer[i];
    out.right_valid[i] = m.right_valid._buffer[i];
  }
  return {};
}

/// A received `sensor_msgs/Image` as a view of its pixels, without a copy (the view lives as
/// long as the sample). Encodings `rgb8`, `bgr8` and `mono8`; the size > 0, `step` at least a
/// row, and `data` at least `step · height` bytes. Refused whole, `out` untouched, otherwise.
inline SampleCheck image_view_of(const msg::Image& m, vision::ImageView& out) noexcept {
  if (m.encoding == nullptr) return {Status::invalid_argument, "no encoding"};
  vision::PixelFormat f;
  if (std::strcmp(m.encoding, "rgb8") == 0)
    f = vision::PixelFormat::rgb8;
  else if (std::strcmp(m.encoding, "bgr8") == 0)
    f = vision::PixelFormat::bgr8;
  else if (std::strcmp(m.encoding, "mono8") == 0)
    f = vision::PixelFormat::gray8;
  else
    return {Status::invalid_argument, "an encoding other than rgb8, bgr8 or mono8"};
  if (m.width == 0 || m.height == 0 || m.width > 32768 || m.height > 32768)
    return {Status::invalid_argument, "a width or height of 0 or above 32768"};
  const std::uint64_t row = std::uint64_t{m.width} * std::uint64_t(vision::channels(f));
  if (m.step < row) return {Status::invalid_argument, "a step shorter than a row"};
  if (m.data._buffer == nullptr || std::uint64_t{m.data._length} < std::uint64_t{m.step} * m.height)
    return {Status::invalid_argument, "fewer data bytes than step times height"};
  out = vision::ImageView{m.data._buffer, static_cast<int>(m.width), static_cast<int>(m.height),
                          static_cast<std::ptrdiff_t>(m.step), f};
  return {};
}

/// A received `sensor_msgs/CameraInfo` as a camera: K, the size, and D by `distortion_model`
/// (`plumb_bob`: 5 coefficients k1 k2 p1 p2 k3; `rational_polynomial`: 8; `equidistant`: 4; an
/// empty model with an empty D: no distortion), as the ROS camera_calibration writes them.
/// Refused whole, `out` untouched, when the size is 0, K is not finite, has fx or fy ≤ 0, a
/// skew or a last row other than [0 0 1], D does not fit its model or is not finite, or the
/// binning or the region of interest is not the full image (not supported).
inline SampleCheck camera_from(const msg::CameraInfo& m, PinholeCamera<double>& out) noexcept {
  if (m.width == 0 || m.height == 0 || m.width > 32768 || m.height > 32768)
    return {Status::invalid_argument, "a width or height of 0 or above 32768"};
  for (double k : m.k)
    if (!std::isfinite(k)) return {Status::non_finite_input, "a non-finite K"};
  if (!(m.k[0] > 0) || !(m.k[4] > 0)) return {Status::invalid_argument, "fx or fy not > 0"};
  if (m.k[1] != 0) return {Status::invalid_argument, "a skew (K[1]) other than 0"};
  if (m.k[3] != 0 || m.k[6] != 0 || m.k[7] != 0 || m.k[8] != 1)
    return {Status::invalid_argument, "K's last row not [0 0 1] or K[3] not 0"};
  if (m.binning_x > 1 || m.binning_y > 1) return {Status::invalid_argument, "binning"};
  if (!(m.roi.width == 0 && m.roi.height == 0) &&
      !(m.roi.x_offset == 0 && m.roi.y_offset == 0 && m.roi.width == m.width &&
        m.roi.height == m.height))
    return {Status::invalid_argument, "a region of interest other than the full image"};
  const std::uint32_t n = m.d._length;
  if (n > 0 && m.d._buffer == nullptr) return {Status::invalid_argument, "D without its buffer"};
  for (std::uint32_t i = 0; i < n; ++i)
    if (!std::isfinite(m.d._buffer[i])) return {Status::non_finite_input, "a non-finite D"};
  const char* model = m.distortion_model == nullptr ? "" : m.distortion_model;
  PinholeCamera<double> cam;
  cam.fx = m.k[0];
  cam.fy = m.k[4];
  cam.cx = m.k[2];
  cam.cy = m.k[5];
  cam.width = static_cast<int>(m.width);
  cam.height = static_cast<int>(m.height);
  if (std::strcmp(model, "plumb_bob") == 0) {
    if (n != 5) return {Status::invalid_argument, "plumb_bob with a D of other than 5"};
    cam.distortion = BrownConrady<double>::from_opencv(m.d._buffer, 5);
  } else if (std::strcmp(model, "rational_polynomial") == 0) {
    if (n != 8) return {Status::invalid_argument, "rational_polynomial with a D of other than 8"};
    cam.distortion = BrownConrady<double>::from_opencv(m.d._buffer, 8);
  } else if (std::strcmp(model, "equidistant") == 0) {
    if (n != 4) return {Status::invalid_argument, "equidistant with a D of other than 4"};
    Equidistant<double> f;
    f.k1 = m.d._buffer[0];
    f.k2 = m.d._buffer[1];
    f.k3 = m.d._buffer[2];
    f.k4 = m.d._buffer[3];
    cam.fisheye = f;
  } else if (model[0] != '\0' || n != 0) {
    return {Status::invalid_argument,
            "a distortion_model other than plumb_bob, rational_polynomial or equidistant"};
  }
  if (!cam.usable()) return {Status::invalid_argument, "unusable intrinsics"};
  out = cam;
  return {};
}

/// A `sensor_msgs/Image` with storage for one image of the size and encoding given at
/// construction (`rgb8`, `bgr8` or `mono8`, rows packed: step = width · channels), as a
/// camera driver publishes it. `set` copies the pixels in without an allocation.
class ImageSample {
 public:
  ImageSample(int width, int height, vision::PixelFormat format, std::string frame_id)
      : frame_(std::move(frame_id)) {
    if (width <= 0 || height <= 0 || width > 32768 || height > 32768)
      throw std::invalid_argument("parallax::ros2::ImageSample: the size must be in [1, 32768]");
    encoding_ = format == vision::PixelFormat::rgb8   ? "rgb8"
                : format == vision::PixelFormat::bgr8 ? "bgr8"
                                                      : "mono8";
    format_ = format;
    const std::size_t step = static_cast<std::size_t>(width) * vision::channels(format);
    pixels_.assign(step * static_cast<std::size_t>(height), 0);
    msg_.header.frame_id = frame_.data();
    msg_.height = static_cast<std::uint32_t>(height);
    msg_.width = static_cast<std::uint32_t>(width);
    msg_.encoding = encoding_.data();
    msg_.is_bigendian = 0;
    msg_.step = static_cast<std::uint32_t>(step);
    msg_.data = {static_cast<std::uint32_t>(pixels_.size()),
                 static_cast<std::uint32_t>(pixels_.size()), pixels_.data(), false};
  }
  ImageSample(const ImageSample&) = delete;
  ImageSample& operator=(const ImageSample&) = delete;

  /// Copies `img` in, stamped `stamp_ns` (its capture time, ROS time). False, and the sample
  /// unchanged, when `img` has another size or pixel format than the sample's.
  bool set(const vision::ImageView& img, std::int64_t stamp_ns) noexcept {
    if (img.data == nullptr || img.width != static_cast<int>(msg_.width) ||
        img.height != static_cast<int>(msg_.height) || img.format != format_)
      return false;
    const std::size_t step = msg_.step;
    for (int v = 0; v < img.height; ++v)
      std::memcpy(pixels_.data() + step * static_cast<std::size_t>(v),
                  img.data + img.stride * static_cast<std::ptrdiff_t>(v), step);
    msg_.header.stamp = to_time(stamp_ns);
    return true;
  }
  const msg::Image& msg() const noexcept { return msg_; }

 private:
  std::string frame_, encoding_;
  vision::PixelFormat format_ = vision::PixelFormat::rgb8;
  std::vector<std::uint8_t> pixels_;
  msg::Image msg_{};
};

/// A `sensor_msgs/CameraInfo` of a camera, as the ROS camera_calibration files hold it: K, D
/// by its model (`plumb_bob`, `rational_polynomial` or `equidistant`), R the identity and
/// P = [K | 0] (the camera on its own: a stereo rig's extrinsics are not carried here), no
/// binning, the full image as the region of interest. `camera_from` reads it back.
class CameraInfoSample {
 public:
  CameraInfoSample(const PinholeCamera<double>& c, std::string frame_id)
      : frame_(std::move(frame_id)) {
    if (!c.usable())
      throw std::invalid_argument("parallax::ros2::CameraInfoSample: unusable intrinsics");
    int n = 0;
    if (c.fisheye) {
      model_ = "equidistant";
      d_ = {c.fisheye->k1, c.fisheye->k2, c.fisheye->k3, c.fisheye->k4};
      n = 4;
    } else {
      n = c.distortion ? c.distortion->opencv_size() : 5;
      if (n > 8)
        throw std::invalid_argument(
            "parallax::ros2::CameraInfoSample: CameraInfo has no distortion model with "
            "thin-prism or tilt terms");
      model_ = n == 8 ? "rational_polynomial" : "plumb_bob";
      for (int i = 0; i < n; ++i)
        d_[static_cast<std::size_t>(i)] = c.distortion ? c.distortion->opencv(i) : 0.0;
    }
    msg_.header.frame_id = frame_.data();
    msg_.height = static_cast<std::uint32_t>(c.height);
    msg_.width = static_cast<std::uint32_t>(c.width);
    msg_.distortion_model = model_.data();
    msg_.d = {static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(n), d_.data(), false};
    const double k[9] = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
    for (int i = 0; i < 9; ++i) {
      msg_.k[i] = k[i];
      msg_.r[i] = i % 4 == 0 ? 1.0 : 0.0;
    }
    const double p[12] = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
    for (int i = 0; i < 12; ++i) msg_.p[i] = p[i];
  }
  CameraInfoSample(const CameraInfoSample&) = delete;
  CameraInfoSample& operator=(const CameraInfoSample&) = delete;

  /// Stamped `stamp_ns` (ROS time): a driver stamps each camera_info as its image.
  void set_stamp(std::int64_t stamp_ns) noexcept { msg_.header.stamp = to_time(stamp_ns); }
  const msg::CameraInfo& msg() const noexcept { return msg_; }

 private:
  std::string frame_, model_;
  std::array<double, 8> d_{};
  msg::CameraInfo msg_{};
};

/// A `std_msgs/Float64MultiArray` of N joint commands [rad or rad/s] with fixed storage:
/// ros2_control's `forward_command_controller` reads `data` alone (the layout stays empty).
template <int N>
class JointCommandSample {
 public:
  JointCommandSample() { msg_.data = {N, N, data_.data(), false}; }
  JointCommandSample(const JointCommandSample&) = delete;
  JointCommandSample& operator=(const JointCommandSample&) = delete;
  template <class Vec>
  void set(const Vec& q) noexcept {
    for (int i = 0; i < N; ++i) data_[static_cast<std::size_t>(i)] = q(i);
  }
  const msg::Float64MultiArray& msg() const noexcept { return msg_; }

 private:
  std::array<double, N> data_{};
  msg::Float64MultiArray msg_{};
};

}  // namespace parallax::ros2
