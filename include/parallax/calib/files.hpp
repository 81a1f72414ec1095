/// @file
/// Calibration files as labs have them: the optional component `parallax::calib`,
/// on yaml-cpp (Debian `libyaml-cpp-dev`).
/// - One camera: `load_camera` reads a ROS `camera_info` YAML (as `camera_calibration` writes
///   it) or an OpenCV FileStorage YAML (`%YAML:1.0`, `!!opencv-matrix` nodes, as
///   `cv::FileStorage` writes it). `save_camera` writes either.
/// - A stereo pair: `load_stereo` reads OpenCV's stereo calibration output (`K1 D1 K2 D2 R T`,
///   and the image size when present); `save_stereo` writes it.
/// - The hand–eye pose: `load_hand_eye` / `save_hand_eye`, a small YAML of this project's.
///
/// Conventions (docs/calibration.md):
/// - OpenCV's R, T map a point from the left camera frame to the right: X_r = R·X_l + T. So
///   `rig.right_T_sensor * rig.left_T_sensor.inverse() == [R | T]`.
/// - The rig's sensor frame {S} is the mid-baseline frame of design.md §1: its origin halfway
///   between the optical centres, x from the left centre to the right one, z the mean of the
///   two optical axes made orthogonal to x, and y = z × x. For an ideal parallel or symmetric
///   verged rig this is exactly `StereoRig::parallel` / `verged`.
///
/// Every problem throws `FileError` naming the file, the key and what is wrong. A loader
/// returns a complete value or throws: nothing is half-loaded.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"

namespace parallax::calib {

/// What went wrong with a calibration file; the message names the file, the key and the
/// problem.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A calibrated pair: each camera's intrinsics and the rig's extrinsics (conventions above).
struct StereoCalibration {
  PinholeCamera<double> left, right;
  StereoRig<double> rig;
};

/// The two layouts `save_camera` writes.
enum class CameraFormat { ros, opencv };

namespace detail {

[[noreturn]] inline void fail(const std::string& path, const std::string& key,
                              const std::string& what) {
  throw FileError("parallax::calib: " + path + (key.empty() ? "" : ": " + key) + ": " + what);
}

/// The file parsed. yaml-cpp reads OpenCV's `%YAML:1.0` first line and its `!!opencv-matrix`
/// tags as they are (tested on files OpenCV wrote).
inline YAML::Node parse(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "", "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    YAML::Node root = YAML::Load(ss.str());
    if (!root.IsMap()) fail(path, "", "not a YAML mapping of calibration keys");
    return root;
  } catch (const YAML::Exception& e) {
    fail(path, "", std::string("not valid YAML: ") + e.what());
  }
}

inline YAML::Node need(const YAML::Node& root, const std::string& path, const std::string& key) {
  const YAML::Node n = root[key];
  if (!n) fail(path, key, "missing");
  return n;
}

inline double number(const YAML::Node& n, const std::string& path, const std::string& key) {
  if (!n.IsScalar()) fail(path, key, "not a number");
  double v = 0;
  // yaml-cpp reads ".nan" / ".inf"; OpenCV writes them as ".Nan" / ".Inf".
  const std::string s = n.Scalar();
  if (s == ".Nan" || s == ".NaN" || s == ".nan") return NAN;
  if (s == ".Inf" || s == ".inf" || s == "+.Inf") return INFINITY;
  if (s == "-.Inf" || s == "-.inf") return -INFINITY;
  if (!YAML::convert<double>::decode(n, v)) fail(path, key, "not a number: '" + s + "'");
  return v;
}

inline int positive_int(const YAML::Node& root, const std::string& path, const std::string& key) {
  const YAML::Node n = need(root, path, key);
  long v = 0;
  if (!n.IsScalar() || !YAML::convert<long>::decode(n, v))
    fail(path, key,
         "not an integer: '" + (n.IsScalar() ? n.Scalar() : std::string("(not a scalar)")) + "'");
  if (v <= 0 || v > (1 << 16)) fail(path, key, "must be in [1, 65536], got " + std::to_string(v));
  return static_cast<int>(v);
}

/// A matrix node `{rows, cols, data: [...]}` (ROS; OpenCV adds `dt` and its tag), row-major.
/// `rows`/`cols` < 0: any size. The data must be rows × cols numbers; whether they must be
/// finite is the caller's check.
inline std::vector<double> matrix(const YAML::Node& root, const std::string& path,
                                  const std::string& key, int rows, int cols,
                                  int* got_rows = nullptr, int* got_cols = nullptr) {
  const YAML::Node m = need(root, path, key);
  if (!m.IsMap()) fail(path, key, "not a matrix (a mapping with rows, cols and data)");
  const YAML::Node r = m["rows"], c = m["cols"], d = m["data"];
  if (!r || !c || !d) fail(path, key, "a matrix needs rows, cols and data");
  int nr = 0, nc = 0;
  if (!r.IsScalar() || !c.IsScalar() || !YAML::convert<int>::decode(r, nr) ||
      !YAML::convert<int>::decode(c, nc) || nr <= 0 || nc <= 0 || nr > 64 || nc > 64)
    fail(path, key, "rows and cols must be integers in [1, 64]");
  if (const YAML::Node dt = m["dt"];
      dt && (!dt.IsScalar() || (dt.Scalar() != "d" && dt.Scalar() != "f")))
    fail(path, key,
         "dt must be d or f (double or float), got '" +
             (dt.IsScalar() ? dt.Scalar() : std::string("?")) + "'");
  if ((rows > 0 && nr != rows) || (cols > 0 && nc != cols))
    fail(path, key,
         "must be " + std::to_string(rows) + " x " + std::to_string(cols) + ", is " +
             std::to_string(nr) + " x " + std::to_string(nc));
  if (!d.IsSequence() || static_cast<int>(d.size()) != nr * nc)
    fail(path, key, "data must be a list of rows x cols = " + std::to_string(nr * nc) + " numbers");
  std::vector<double> v;
  v.reserve(d.size());
  for (const YAML::Node& x : d) v.push_back(number(x, path, key));
  if (got_rows) *got_rows = nr;
  if (got_cols) *got_cols = nc;
  return v;
}

/// K (3 × 3) and D (4, 5, or 8/12/14 with the rational / prism terms zero) into a camera.
inline PinholeCamera<double> camera_from(const YAML::Node& root, const std::string& path,
                                         const std::string& k_key, const std::string& d_key,
                                         int width, int height) {
  const std::vector<double> k = matrix(root, path, k_key, 3, 3);
  for (double x : k)
    if (!std::isfinite(x)) fail(path, k_key, "has a non-finite value");
  if (!(k[0] > 0))
    fail(path, k_key, "fx (row 1, column 1) must be > 0, got " + std::to_string(k[0]));
  if (!(k[4] > 0))
    fail(path, k_key, "fy (row 2, column 2) must be > 0, got " + std::to_string(k[4]));
  if (k[1] != 0) fail(path, k_key, "a skew (row 1, column 2) other than 0 is not supported");
  if (k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1)
    fail(path, k_key, "the last row must be [0, 0, 1] and K(2,1) 0");
  int dr = 0, dc = 0;
  const std::vector<double> d = matrix(root, path, d_key, -1, -1, &dr, &dc);
  if (dr != 1 && dc != 1) fail(path, d_key, "must be a row or a column of coefficients");
  const std::size_t n = d.size();
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    fail(path, d_key,
         "must have 4, 5, 8, 12 or 14 coefficients (OpenCV's layouts), has " + std::to_string(n));
  for (double x : d)
    if (!std::isfinite(x)) fail(path, d_key, "has a non-finite value");
  for (std::size_t i = 5; i < n; ++i)
    if (d[i] != 0)
      fail(path, d_key,
           "coefficient " + std::to_string(i + 1) +
               " (rational or thin-prism) is not 0: only plumb_bob (k1 k2 p1 p2 k3) is supported");
  PinholeCamera<double> cam;
  cam.fx = k[0];
  cam.fy = k[4];
  cam.cx = k[2];
  cam.cy = k[5];
  cam.width = width;
  cam.height = height;
  BrownConrady<double> bc;
  bc.k1 = d[0];
  bc.k2 = d[1];
  bc.p1 = d[2];
  bc.p2 = d[3];
  bc.k3 = n > 4 ? d[4] : 0.0;
  cam.distortion = bc;
  try {
    cam.validate();
  } catch (const std::invalid_argument& e) {
    fail(path, k_key, e.what());
  }
  return cam;
}

inline std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

inline std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + g17(v[i]);
  return s + "]";
}

inline std::vector<double> k_of(const PinholeCamera<double>& c) {
  return {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
}
inline std::vector<double> d_of(const PinholeCamera<double>& c) {
  const BrownConrady<double> d = c.distortion ? *c.distortion : BrownConrady<double>();
  return {d.k1, d.k2, d.p1, d.p2, d.k3};
}

inline void opencv_matrix(std::ostream& o, const std::string& key, int rows, int cols,
                          const std::vector<double>& v) {
  o << key << ": !!opencv-matrix\n   rows: " << rows << "\n   cols: " << cols
    << "\n   dt: d\n   data: " << list(v) << "\n";
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, "", "cannot open the file for writing");
  out << text;
  out.close();
  if (!out) fail(path, "", "could not write the file");
}

/// R must be a rotation: ‖RᵀR − I‖ (max entry) ≤ 1e-6 and det R = +1 (to 1e-6).
inline Mat3<double> rotation(const std::vector<double>& r, const std::string& path,
                             const std::string& key) {
  for (double x : r)
    if (!std::isfinite(x)) fail(path, key, "has a non-finite value");
  Mat3<double> m;
  m << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  const double ortho = (m.transpose() * m - Mat3<double>::Identity()).cwiseAbs().maxCoeff();
  if (!(ortho <= 1e-6))
    fail(path, key, "is not a rotation: max |R^T R - I| = " + g17(ortho) + " > 1e-6");
  const double det = m.determinant();
  if (!(std::abs(det - 1) <= 1e-6))
    fail(path, key, "is not a rotation: det R = " + g17(det) + ", not +1");
  return m;
}

}  // namespace detail

/// One camera from a ROS `camera_info` YAML or an OpenCV FileStorage YAML (both use
/// `image_width`, `image_height`, `camera_matrix` and `distortion_coefficients`, a matrix being
/// `{rows, cols, data}`; OpenCV adds `dt` and its tag). ROS's `distortion_model` must be
/// `plumb_bob` (or absent in OpenCV files). Throws `FileError`.
inline PinholeCamera<double> load_camera(const std::string& path) {
  const YAML::Node root = detail::parse(path);
  if (const YAML::Node m = root["distortion_model"]) {
    if (!m.IsScalar() || m.Scalar() != "plumb_bob")
      detail::fail(path, "distortion_model",
                   "'" + (m.IsScalar() ? m.Scalar() : std::string("?")) +
                       "' is not supported (only plumb_bob, Brown-Conrady k1 k2 p1 p2 k3)");
  }
  const int w = detail::positive_int(root, path, "image_width");
  const int h = detail::positive_int(root, path, "image_height");
  return detail::camera_from(root, path, "camera_matrix", "distortion_coefficients", w, h);
}

/// Writes `camera` as a ROS `camera_info` YAML (with the identity rectification and the
/// projection matrix [K | 0], as for a mono camera; `name` is `camera_name`) or an OpenCV
/// FileStorage YAML. Numbers with 17 significant digits: `load_camera` gives back the same
/// doubles. Throws `FileError` (cannot write) or std::invalid_argument (an invalid camera).
inline void save_camera(const std::string& path, const PinholeCamera<double>& camera,
                        CameraFormat format = CameraFormat::ros,
                        const std::string& name = "camera") {
  camera.validate();
  if (camera.width <= 0 || camera.height <= 0)
    throw std::invalid_argument(
        "parallax::calib::save_camera: the camera needs its image size (width, height > 0)");
  std::ostringstream o;
  const std::vector<double> k = detail::k_of(camera), d = detail::d_of(camera);
  if (format == CameraFormat::opencv) {
    o << "%YAML:1.0\n---\nimage_width: " << camera.width << "\nimage_height: " << camera.height
      << "\n";
    detail::opencv_matrix(o, "camera_matrix", 3, 3, k);
    detail::opencv_matrix(o, "distortion_coefficients", 1, 5, d);
  } else {
    o << "image_width: " << camera.width << "\nimage_height: " << camera.height
      << "\ncamera_name: " << name
      << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: " << detail::list(k)
      << "\ndistortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: "
      << detail::list(d)
      << "\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
         "projection_matrix:\n  rows: 3\n  cols: 4\n  data: "
      << detail::list({camera.fx, 0, camera.cx, 0, 0, camera.fy, camera.cy, 0, 0, 0, 1, 0}) << "\n";
  }
  detail::write_file(path, o.str());
}

/// The rig whose cameras are related by OpenCV's X_r = R·X_l + T, in the mid-baseline sensor
/// frame (conventions above). Throws std::invalid_argument if the centres coincide or the
/// optical axes are parallel to the baseline.
inline StereoRig<double> rig_from_opencv(const Mat3<double>& r, const Vec3<double>& t) {
  const Vec3<double> c_r = -r.transpose() * t;  // the right centre in the left frame
  const double b = c_r.norm();
  if (!(b >= StereoRig<double>::min_baseline()))
    throw std::invalid_argument("parallax::calib: the two optical centres coincide (|T| < 1e-6 m)");
  const Vec3<double> x = c_r / b;
  const Vec3<double> mean_axis =
      0.5 * (Vec3<double>::UnitZ() + r.transpose() * Vec3<double>::UnitZ());
  Vec3<double> z = mean_axis - mean_axis.dot(x) * x;
  if (!(z.norm() > 1e-6))
    throw std::invalid_argument("parallax::calib: the optical axes are parallel to the baseline");
  z.normalize();
  const Vec3<double> y = z.cross(x);
  Pose<double> left_T_sensor = Pose<double>::Identity();
  left_T_sensor.linear().col(0) = x;
  left_T_sensor.linear().col(1) = y;
  left_T_sensor.linear().col(2) = z;
  left_T_sensor.translation() = 0.5 * c_r;
  Pose<double> right_T_left = Pose<double>::Identity();
  right_T_left.linear() = r;
  right_T_left.translation() = t;
  return StereoRig<double>::from_extrinsics(left_T_sensor, right_T_left * left_T_sensor);
}

/// A stereo pair from OpenCV's stereo calibration YAML: `K1 D1 K2 D2 R T` (`M1`/`M2` for the
/// camera matrices are accepted, as OpenCV's stereo_calib sample names them), and
/// `image_width` / `image_height` when present (else the image size is 0 × 0: unbounded).
/// Throws `FileError`.
inline StereoCalibration load_stereo(const std::string& path) {
  const YAML::Node root = detail::parse(path);
  int w = 0, h = 0;
  if (root["image_width"] || root["image_height"]) {
    w = detail::positive_int(root, path, "image_width");
    h = detail::positive_int(root, path, "image_height");
  }
  const std::string k1 = root["K1"] || !root["M1"] ? "K1" : "M1";
  const std::string k2 = root["K2"] || !root["M2"] ? "K2" : "M2";
  StereoCalibration s;
  s.left = detail::camera_from(root, path, k1, "D1", w, h);
  s.right = detail::camera_from(root, path, k2, "D2", w, h);
  const Mat3<double> r = detail::rotation(detail::matrix(root, path, "R", 3, 3), path, "R");
  int tr = 0, tc = 0;
  const std::vector<double> t = detail::matrix(root, path, "T", -1, -1, &tr, &tc);
  if (t.size() != 3) detail::fail(path, "T", "must be 3 x 1 (or 1 x 3)");
  for (double x : t)
    if (!std::isfinite(x)) detail::fail(path, "T", "has a non-finite value");
  try {
    s.rig = rig_from_opencv(r, Vec3<double>(t[0], t[1], t[2]));
  } catch (const std::invalid_argument& e) {
    detail::fail(path, "T", e.what());
  }
  return s;
}

/// Writes `s` as OpenCV's stereo YAML (`image_width`, `image_height` if the left camera has
/// a size, `K1 D1 K2 D2 R T`), R, T from the rig: X_r = R·X_l + T. `load_stereo` gives back
/// the same cameras and a rig equal to 1e-12. Throws `FileError` or std::invalid_argument.
inline void save_stereo(const std::string& path, const StereoCalibration& s) {
  s.left.validate();
  s.right.validate();
  s.rig.validate();
  const Pose<double> right_T_left =
      s.rig.right_T_sensor * s.rig.left_T_sensor.inverse(Eigen::Isometry);
  const Mat3<double> r = right_T_left.linear();
  const Vec3<double> t = right_T_left.translation();
  std::ostringstream o;
  o << "%YAML:1.0\n---\n";
  if (s.left.width > 0)
    o << "image_width: " << s.left.width << "\nimage_height: " << s.left.height << "\n";
  detail::opencv_matrix(o, "K1", 3, 3, detail::k_of(s.left));
  detail::opencv_matrix(o, "D1", 1, 5, detail::d_of(s.left));
  detail::opencv_matrix(o, "K2", 3, 3, detail::k_of(s.right));
  detail::opencv_matrix(o, "D2", 1, 5, detail::d_of(s.right));
  detail::opencv_matrix(
      o, "R", 3, 3,
      {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)});
  detail::opencv_matrix(o, "T", 3, 1, {t.x(), t.y(), t.z()});
  detail::write_file(path, o.str());
}

/// The hand–eye pose flange_T_sensor (the sensor frame in the flange frame) from this
/// project's YAML (docs/calibration.md):
///     flange_T_sensor:
///       rotation: [r00, r01, r02, r10, r11, r12, r20, r21, r22]   # row-major
///       translation: [x, y, z]                                    # [m]
/// Throws `FileError`.
inline Pose<double> load_hand_eye(const std::string& path) {
  const YAML::Node root = detail::parse(path);
  const YAML::Node he = detail::need(root, path, "flange_T_sensor");
  if (!he.IsMap())
    detail::fail(path, "flange_T_sensor", "must be a mapping with rotation and translation");
  auto numbers = [&](const char* key, std::size_t n) {
    const std::string full = std::string("flange_T_sensor.") + key;
    const YAML::Node v = he[key];
    if (!v) detail::fail(path, full, "missing");
    if (!v.IsSequence() || v.size() != n)
      detail::fail(path, full, "must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const YAML::Node& x : v) out.push_back(detail::number(x, path, full));
    return out;
  };
  const Mat3<double> r = detail::rotation(numbers("rotation", 9), path, "flange_T_sensor.rotation");
  const std::vector<double> t = numbers("translation", 3);
  for (double x : t)
    if (!std::isfinite(x))
      detail::fail(path, "flange_T_sensor.translation", "has a non-finite value");
  Pose<double> p = Pose<double>::Identity();
  p.linear() = r;
  p.translation() = Vec3<double>(t[0], t[1], t[2]);
  return p;
}

/// Writes `flange_T_sensor` in the layout `load_hand_eye` reads. Throws `FileError`.
inline void save_hand_eye(const std::string& path, const Pose<double>& flange_T_sensor) {
  const Mat3<double> r = flange_T_sensor.linear();
  const Vec3<double> t = flange_T_sensor.translation();
  std::ostringstream o;
  o << "# parallax hand-eye pose: the sensor frame in the flange frame (docs/calibration.md)\n"
    << "flange_T_sensor:\n  rotation: "
    << detail::list(
           {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)})
    << "  # row-major\n  translation: " << detail::list({t.x(), t.y(), t.z()}) << "  # [m]\n";
  detail::write_file(path, o.str());
}

}  // namespace parallax::calib
