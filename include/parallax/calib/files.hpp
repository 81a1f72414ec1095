/// @file
/// Calibration files as labs have them: the optional component `parallax::calib`,
/// on yaml-cpp (Debian `libyaml-cpp-dev`).
/// - One camera: `load_camera` reads a ROS `camera_info` YAML (as `camera_calibration` writes
///   it) or an OpenCV FileStorage YAML (`%YAML:1.0`, `!!opencv-matrix` nodes, as
///   `cv::FileStorage` writes it). `save_camera` writes either.
/// - A stereo pair: `load_stereo` reads OpenCV's stereo calibration output, in one file
///   (`K1 D1 K2 D2 R T`, and the image size when present) or in the two files of OpenCV's
///   stereo_calib sample (intrinsics, extrinsics), with the length unit of T said by the
///   caller; `load_stereo_ros` reads a ROS camera_calibration stereo pair (left.yaml,
///   right.yaml); `save_stereo` writes the one-file form.
/// - Lens models: OpenCV's 4-, 5-, 8-, 12- and 14-coefficient vectors and the fisheye
///   (ROS `equidistant`).
/// - The hand–eye pose: `load_hand_eye` / `save_hand_eye`, a small YAML of this project's, and
///   the stations it is calibrated from (`load_hand_eye_stations`; the solver is
///   calib/hand_eye.hpp).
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

#include <algorithm>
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

inline StereoRig<double> rig_from_opencv(const Mat3<double>& r, const Vec3<double>& t);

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

/// The lens model a file names in `distortion_model` (ROS camera_info's key; also read in
/// OpenCV files, which have no such key and are then told by the length of D).
enum class LensModel { by_length, plumb_bob, rational_polynomial, equidistant };

inline LensModel lens_model(const YAML::Node& root, const std::string& path) {
  const YAML::Node m = root["distortion_model"];
  if (!m) return LensModel::by_length;
  const std::string name = m.IsScalar() ? m.Scalar() : std::string("(not a scalar)");
  if (name == "plumb_bob") return LensModel::plumb_bob;
  if (name == "rational_polynomial") return LensModel::rational_polynomial;
  if (name == "equidistant") return LensModel::equidistant;
  fail(path, "distortion_model",
       "'" + name + "' is not supported (plumb_bob, rational_polynomial or equidistant)");
}

/// K (3 × 3) and D into a camera. D in OpenCV's order: 4, 5, 8, 12 or 14 coefficients
/// (plumb_bob, rational, thin prism, tilt), or 4 for the equidistant fisheye.
inline PinholeCamera<double> camera_from(const YAML::Node& root, const std::string& path,
                                         const std::string& k_key, const std::string& d_key,
                                         int width, int height,
                                         LensModel model = LensModel::by_length) {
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
  for (double x : d)
    if (!std::isfinite(x)) fail(path, d_key, "has a non-finite value");
  PinholeCamera<double> cam;
  cam.fx = k[0];
  cam.fy = k[4];
  cam.cx = k[2];
  cam.cy = k[5];
  cam.width = width;
  cam.height = height;
  if (model == LensModel::equidistant) {
    if (n != 4)
      fail(path, d_key,
           "the equidistant (fisheye) model has 4 coefficients k1 k2 k3 k4, got " +
               std::to_string(n));
    Equidistant<double> f;
    f.k1 = d[0];
    f.k2 = d[1];
    f.k3 = d[2];
    f.k4 = d[3];
    cam.fisheye = f;
  } else {
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
      fail(path, d_key,
           "must have 4, 5, 8, 12 or 14 coefficients (OpenCV's layouts), has " + std::to_string(n));
    if (model == LensModel::plumb_bob)
      for (std::size_t i = 5; i < n; ++i)
        if (d[i] != 0)
          fail(path, d_key,
               "coefficient " + std::to_string(i + 1) +
                   " (rational, thin prism or tilt) is not 0, but distortion_model says "
                   "plumb_bob (k1 k2 p1 p2 k3): say rational_polynomial, or drop the key");
    if (model == LensModel::rational_polynomial && n < 8)
      fail(path, d_key,
           "distortion_model rational_polynomial needs 8 coefficients (k1 k2 p1 p2 k3 k4 k5 "
           "k6), has " +
               std::to_string(n));
    cam.distortion = BrownConrady<double>::from_opencv(d.data(), static_cast<int>(n));
  }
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
/// D as OpenCV orders it: the shortest vector (5, 8, 12, 14) that holds the camera's
/// coefficients, or the fisheye's 4.
inline std::vector<double> d_of(const PinholeCamera<double>& c) {
  if (c.fisheye) return {c.fisheye->k1, c.fisheye->k2, c.fisheye->k3, c.fisheye->k4};
  const BrownConrady<double> d = c.distortion ? *c.distortion : BrownConrady<double>();
  std::vector<double> v(static_cast<std::size_t>(d.opencv_size()));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = d.opencv(static_cast<int>(i));
  return v;
}

/// ROS camera_info's name of the camera's model; throws for the thin-prism and tilt terms,
/// which camera_info cannot name.
inline std::string ros_model_of(const PinholeCamera<double>& c) {
  if (c.fisheye) return "equidistant";
  const std::size_t n = d_of(c).size();
  if (n == 5) return "plumb_bob";
  if (n == 8) return "rational_polynomial";
  throw std::invalid_argument(
      "parallax::calib: ROS camera_info has no distortion model with thin-prism or tilt terms "
      "(s1 ... s4, tau_x, tau_y): save it as CameraFormat::opencv");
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

/// R must be a rotation: ‖RᵀR − I‖ (max entry) ≤ `tolerance` and det R = +1 (to the same).
inline Mat3<double> rotation(const std::vector<double>& r, const std::string& path,
                             const std::string& key, double tolerance = 1e-6) {
  for (double x : r)
    if (!std::isfinite(x)) fail(path, key, "has a non-finite value");
  Mat3<double> m;
  m << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  const double ortho = (m.transpose() * m - Mat3<double>::Identity()).cwiseAbs().maxCoeff();
  if (!(ortho <= tolerance))
    fail(path, key, "is not a rotation: max |R^T R - I| = " + g17(ortho) + " > " + g17(tolerance));
  const double det = m.determinant();
  if (!(std::abs(det - 1) <= tolerance))
    fail(path, key, "is not a rotation: det R = " + g17(det) + ", not +1");
  return m;
}

/// A matrix that is a rotation to printing precision (camera_calibration prints its
/// rectification matrices to 6–8 decimals) made one exactly, through its unit quaternion: for
/// such a matrix this is the nearest rotation to second order in the printing error.
inline Mat3<double> nearest_rotation(const Mat3<double>& m) {
  return Eigen::Quaterniond(m).normalized().toRotationMatrix();
}

/// T (3 numbers) from a matrix node or a plain YAML sequence `[x, y, z]`, scaled to metres.
inline Vec3<double> translation(const YAML::Node& root, const std::string& path,
                                const std::string& key, double metres_per_unit) {
  const YAML::Node n = need(root, path, key);
  std::vector<double> t;
  if (n.IsSequence()) {
    for (const YAML::Node& x : n) t.push_back(number(x, path, key));
  } else {
    int tr = 0, tc = 0;
    t = matrix(root, path, key, -1, -1, &tr, &tc);
  }
  if (t.size() != 3) fail(path, key, "must be 3 x 1 (or 1 x 3, or a list of 3 numbers)");
  for (double x : t)
    if (!std::isfinite(x)) fail(path, key, "has a non-finite value");
  return Vec3<double>(t[0], t[1], t[2]) * metres_per_unit;
}

/// The scale must be a finite positive number of metres per unit of the file's T.
inline void check_unit(double metres_per_unit, const std::string& path) {
  if (!(std::isfinite(metres_per_unit) && metres_per_unit > 0))
    fail(path, "T",
         "metres_per_unit must be finite and > 0 (metres in one unit of T), got " +
             g17(metres_per_unit));
}

/// The baseline a rig may have: [1 mm, 3 m]. Outside it, the unit of T is the likely mistake,
/// so the message says what one unit was taken to be.
inline void check_baseline(const Vec3<double>& t_metres, double metres_per_unit,
                           const std::string& path, const std::string& key) {
  const double b = t_metres.norm();
  if (b >= 1e-3 && b <= 3.0) return;
  const auto g6 = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return std::string(buf);
  };
  fail(path, key,
       "the baseline |T| is " + g6(b / metres_per_unit) + " units = " + g6(b) +
           " m with one unit taken as " + g6(metres_per_unit) +
           " m, outside [0.001, 3] m: say what one unit of T is in metres (metres_per_unit; "
           "OpenCV's stereo calibration gives T in the units of the chessboard square it was "
           "told, e.g. 0.025 for 25 mm squares, 0.001 for millimetres)");
}

/// The rig of a stereo file: R and T (scaled, checked) into the mid-baseline rig.
inline StereoRig<double> rig_of(const Mat3<double>& r, const Vec3<double>& t, double unit,
                                const std::string& path, const std::string& t_key) {
  check_baseline(t, unit, path, t_key);
  try {
    return rig_from_opencv(r, t);
  } catch (const std::invalid_argument& e) {
    fail(path, t_key, e.what());
  }
}

inline void image_size(const YAML::Node& root, const std::string& path, int& w, int& h) {
  if (root["image_width"] || root["image_height"]) {
    w = positive_int(root, path, "image_width");
    h = positive_int(root, path, "image_height");
  }
}

/// The two cameras of an OpenCV stereo file (`K1`/`M1`, `D1`, `K2`/`M2`, `D2`).
inline void stereo_cameras(const YAML::Node& root, const std::string& path, StereoCalibration& s) {
  int w = 0, h = 0;
  image_size(root, path, w, h);
  const LensModel model = lens_model(root, path);
  const std::string k1 = root["K1"] || !root["M1"] ? "K1" : "M1";
  const std::string k2 = root["K2"] || !root["M2"] ? "K2" : "M2";
  s.left = camera_from(root, path, k1, "D1", w, h, model);
  s.right = camera_from(root, path, k2, "D2", w, h, model);
}

}  // namespace detail

/// One camera from a ROS `camera_info` YAML or an OpenCV FileStorage YAML (both use
/// `image_width`, `image_height`, `camera_matrix` and `distortion_coefficients`, a matrix being
/// `{rows, cols, data}`; OpenCV adds `dt` and its tag). The lens model: ROS's
/// `distortion_model` (`plumb_bob`, `rational_polynomial` or `equidistant`, the fisheye);
/// without the key, OpenCV's distortion vector by its length (4, 5, 8, 12 or 14 coefficients:
/// plumb_bob, rational, thin prism, tilt). Throws `FileError`.
inline PinholeCamera<double> load_camera(const std::string& path) {
  const YAML::Node root = detail::parse(path);
  const detail::LensModel model = detail::lens_model(root, path);
  const int w = detail::positive_int(root, path, "image_width");
  const int h = detail::positive_int(root, path, "image_height");
  return detail::camera_from(root, path, "camera_matrix", "distortion_coefficients", w, h, model);
}

/// Writes `camera` as a ROS `camera_info` YAML (with the identity rectification and the
/// projection matrix [K | 0], as for a mono camera; `name` is `camera_name`) or an OpenCV
/// FileStorage YAML. D is the shortest of OpenCV's vectors that holds the coefficients; a
/// fisheye camera is written with `distortion_model: equidistant` in both layouts. Numbers
/// with 17 significant digits: `load_camera` gives back the same doubles. Throws `FileError`
/// (cannot write) or std::invalid_argument (an invalid camera, or thin-prism / tilt terms in
/// the ROS layout, which has no name for them).
inline void save_camera(const std::string& path, const PinholeCamera<double>& camera,
                        CameraFormat format = CameraFormat::ros,
                        const std::string& name = "camera") {
  camera.validate();
  if (camera.width <= 0 || camera.height <= 0)
    throw std::invalid_argument(
        "parallax::calib::save_camera: the camera needs its image size (width, height > 0)");
  std::ostringstream o;
  const std::vector<double> k = detail::k_of(camera), d = detail::d_of(camera);
  const int nd = static_cast<int>(d.size());
  if (format == CameraFormat::opencv) {
    o << "%YAML:1.0\n---\nimage_width: " << camera.width << "\nimage_height: " << camera.height
      << "\n";
    if (camera.fisheye) o << "distortion_model: equidistant\n";
    detail::opencv_matrix(o, "camera_matrix", 3, 3, k);
    detail::opencv_matrix(o, "distortion_coefficients", 1, nd, d);
  } else {
    o << "image_width: " << camera.width << "\nimage_height: " << camera.height
      << "\ncamera_name: " << name
      << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: " << detail::list(k)
      << "\ndistortion_model: " << detail::ros_model_of(camera)
      << "\ndistortion_coefficients:\n  rows: 1\n  cols: " << nd << "\n  data: " << detail::list(d)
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

/// A stereo pair from one OpenCV stereo calibration YAML: `K1 D1 K2 D2 R T` (`M1`/`M2` for the
/// camera matrices are accepted, as OpenCV's stereo_calib sample names them), and
/// `image_width` / `image_height` when present (else the image size is 0 × 0: unbounded).
/// T may be a matrix or a plain list of three numbers; `metres_per_unit` is what one unit of T
/// is in metres (OpenCV writes T in the units of the chessboard square it was given). A
/// baseline outside [1 mm, 3 m] after scaling is refused with a message naming the unit.
/// D may have 4, 5, 8, 12 or 14 coefficients; `distortion_model: equidistant` in the file
/// makes both cameras fisheye. Throws `FileError`.
inline StereoCalibration load_stereo(const std::string& path, double metres_per_unit) {
  detail::check_unit(metres_per_unit, path);
  const YAML::Node root = detail::parse(path);
  StereoCalibration s;
  detail::stereo_cameras(root, path, s);
  const Mat3<double> r = detail::rotation(detail::matrix(root, path, "R", 3, 3), path, "R");
  const Vec3<double> t = detail::translation(root, path, "T", metres_per_unit);
  s.rig = detail::rig_of(r, t, metres_per_unit, path, "T");
  return s;
}

/// The one-file form with T in metres (as `save_stereo` writes it).
inline StereoCalibration load_stereo(const std::string& path) { return load_stereo(path, 1.0); }

/// A stereo pair from the two files OpenCV's `samples/cpp/stereo_calib.cpp` writes:
/// `intrinsics.yml` (`M1 D1 M2 D2`, or `K1 K2`) and `extrinsics.yml` (`R T`, with `R1 R2 P1 P2
/// Q`, which are not needed: the rig is rectified from R and T). Everything else is as in the
/// one-file `load_stereo`; errors name the file they are in.
inline StereoCalibration load_stereo(const std::string& intrinsics_path,
                                     const std::string& extrinsics_path, double metres_per_unit) {
  detail::check_unit(metres_per_unit, extrinsics_path);
  const YAML::Node intrinsics = detail::parse(intrinsics_path);
  const YAML::Node extrinsics = detail::parse(extrinsics_path);
  StereoCalibration s;
  detail::stereo_cameras(intrinsics, intrinsics_path, s);
  const Mat3<double> r = detail::rotation(detail::matrix(extrinsics, extrinsics_path, "R", 3, 3),
                                          extrinsics_path, "R");
  const Vec3<double> t = detail::translation(extrinsics, extrinsics_path, "T", metres_per_unit);
  s.rig = detail::rig_of(r, t, metres_per_unit, extrinsics_path, "T");
  return s;
}

/// A stereo pair from the two camera_info files of ROS's `camera_calibration` in stereo mode
/// (`left.yaml`, `right.yaml`). Each camera is its raw intrinsics and distortion; the rig
/// comes from the rectification: `rectification_matrix` R₁, R₂ rotate each camera into the
/// shared rectified frame, and the right `projection_matrix` P₂ = [f′ 0 c′ₓ Tx; 0 f′ c′ᵧ Ty;
/// 0 0 1 0] holds the baseline, Tx = −f′·B (ROS's CameraInfo definition). So
/// X_r = R₂ᵀ (R₁ X_l + t′), t′ = (Tx / f′ₓ, Ty / f′ᵧ, 0) [m], that is OpenCV's R = R₂ᵀR₁,
/// T = R₂ᵀ t′, and the rig follows as for `load_stereo`. The rectification matrices are printed
/// to 6–8 decimals by camera_calibration: they are accepted as rotations to 1e-5 and replaced
/// by the rotation of their unit quaternion. Throws `FileError` naming the file and the key.
inline StereoCalibration load_stereo_ros(const std::string& left_path,
                                         const std::string& right_path) {
  const YAML::Node left = detail::parse(left_path);
  const YAML::Node right = detail::parse(right_path);
  StereoCalibration s;
  s.left = detail::camera_from(left, left_path, "camera_matrix", "distortion_coefficients",
                               detail::positive_int(left, left_path, "image_width"),
                               detail::positive_int(left, left_path, "image_height"),
                               detail::lens_model(left, left_path));
  s.right = detail::camera_from(right, right_path, "camera_matrix", "distortion_coefficients",
                                detail::positive_int(right, right_path, "image_width"),
                                detail::positive_int(right, right_path, "image_height"),
                                detail::lens_model(right, right_path));
  const auto rect = [](const YAML::Node& root, const std::string& path) {
    return detail::nearest_rotation(
        detail::rotation(detail::matrix(root, path, "rectification_matrix", 3, 3), path,
                         "rectification_matrix", 1e-5));
  };
  const Mat3<double> r1 = rect(left, left_path), r2 = rect(right, right_path);
  const auto projection = [](const YAML::Node& root, const std::string& path) {
    const std::vector<double> p = detail::matrix(root, path, "projection_matrix", 3, 4);
    for (double x : p)
      if (!std::isfinite(x)) detail::fail(path, "projection_matrix", "has a non-finite value");
    if (!(p[0] > 0) || !(p[5] > 0))
      detail::fail(path, "projection_matrix", "f'x and f'y (P(1,1), P(2,2)) must be > 0");
    if (p[8] != 0 || p[9] != 0 || p[10] != 1 || p[11] != 0)
      detail::fail(path, "projection_matrix",
                   "the last row must be [0, 0, 1, 0] (a rectified camera_info)");
    return p;
  };
  const std::vector<double> p1 = projection(left, left_path);
  const std::vector<double> p2 = projection(right, right_path);
  if (p1[3] != 0 || p1[7] != 0)
    detail::fail(left_path, "projection_matrix",
                 "the left camera's Tx, Ty (P(1,4), P(2,4)) must be 0: is this the right camera?");
  const Vec3<double> t_rect(p2[3] / p2[0], p2[7] / p2[5], 0.0);
  const Vec3<double> t = r2.transpose() * t_rect;
  s.rig = detail::rig_of(r2.transpose() * r1, t, 1.0, right_path, "projection_matrix");
  return s;
}

/// Writes `s` as OpenCV's stereo YAML (`image_width`, `image_height` if the left camera has
/// a size, `K1 D1 K2 D2 R T`), R, T [m] from the rig: X_r = R·X_l + T. D is the shortest of
/// OpenCV's vectors that holds both cameras' coefficients; two fisheye cameras add
/// `distortion_model: equidistant` (one fisheye and one not cannot be written: the file has one
/// model). `load_stereo` gives back the same cameras and a rig equal to 1e-12. Throws
/// `FileError` or std::invalid_argument.
inline void save_stereo(const std::string& path, const StereoCalibration& s) {
  s.left.validate();
  s.right.validate();
  s.rig.validate();
  if (s.left.fisheye.has_value() != s.right.fisheye.has_value())
    throw std::invalid_argument(
        "parallax::calib::save_stereo: one camera is fisheye and the other is not; an OpenCV "
        "stereo file has one lens model");
  const Pose<double> right_T_left =
      s.rig.right_T_sensor * s.rig.left_T_sensor.inverse(Eigen::Isometry);
  const Mat3<double> r = right_T_left.linear();
  const Vec3<double> t = right_T_left.translation();
  std::vector<double> d1 = detail::d_of(s.left), d2 = detail::d_of(s.right);
  const std::size_t nd = std::max(d1.size(), d2.size());
  d1.resize(nd, 0.0);
  d2.resize(nd, 0.0);
  std::ostringstream o;
  o << "%YAML:1.0\n---\n";
  if (s.left.width > 0)
    o << "image_width: " << s.left.width << "\nimage_height: " << s.left.height << "\n";
  if (s.left.fisheye) o << "distortion_model: equidistant\n";
  detail::opencv_matrix(o, "K1", 3, 3, detail::k_of(s.left));
  detail::opencv_matrix(o, "D1", 1, static_cast<int>(nd), d1);
  detail::opencv_matrix(o, "K2", 3, 3, detail::k_of(s.right));
  detail::opencv_matrix(o, "D2", 1, static_cast<int>(nd), d2);
  detail::opencv_matrix(
      o, "R", 3, 3,
      {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)});
  detail::opencv_matrix(o, "T", 3, 1, {t.x(), t.y(), t.z()});
  detail::write_file(path, o.str());
}

namespace detail {

/// A pose `{rotation: [9 numbers, row-major], translation: [x, y, z]}` at `node`, named `key`.
inline Pose<double> pose_of(const YAML::Node& node, const std::string& path,
                            const std::string& key) {
  if (!node) fail(path, key, "missing");
  if (!node.IsMap()) fail(path, key, "must be a mapping with rotation and translation");
  auto numbers = [&](const char* part, std::size_t n) {
    const std::string full = key + "." + part;
    const YAML::Node v = node[part];
    if (!v) fail(path, full, "missing");
    if (!v.IsSequence() || v.size() != n)
      fail(path, full, "must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const YAML::Node& x : v) out.push_back(number(x, path, full));
    return out;
  };
  const Mat3<double> r = rotation(numbers("rotation", 9), path, key + ".rotation");
  const std::vector<double> t = numbers("translation", 3);
  for (double x : t)
    if (!std::isfinite(x)) fail(path, key + ".translation", "has a non-finite value");
  Pose<double> p = Pose<double>::Identity();
  p.linear() = r;
  p.translation() = Vec3<double>(t[0], t[1], t[2]);
  return p;
}

}  // namespace detail

/// The hand–eye pose flange_T_sensor (the sensor frame in the flange frame) from this
/// project's YAML (docs/calibration.md):
///     flange_T_sensor:
///       rotation: [r00, r01, r02, r10, r11, r12, r20, r21, r22]   # row-major
///       translation: [x, y, z]                                    # [m]
/// Throws `FileError`.
inline Pose<double> load_hand_eye(const std::string& path) {
  const YAML::Node root = detail::parse(path);
  return detail::pose_of(root["flange_T_sensor"], path, "flange_T_sensor");
}

/// The stations of a hand–eye calibration: at each, the flange in the robot base (forward
/// kinematics) and the target in the sensor frame (as the rig measured it).
struct HandEyeStations {
  std::vector<Pose<double>> base_T_flange, sensor_T_target;
};

/// The stations from this project's YAML (docs/calibration.md), the input of
/// `parallax_calibrate hand-eye`:
///     stations:
///       - base_T_flange: {rotation: [9 numbers, row-major], translation: [x, y, z]}
///         sensor_T_target: {rotation: [...], translation: [...]}
/// Throws `FileError` naming the station and key.
inline HandEyeStations load_hand_eye_stations(const std::string& path) {
  const YAML::Node root = detail::parse(path);
  const YAML::Node list = detail::need(root, path, "stations");
  if (!list.IsSequence() || list.size() == 0)
    detail::fail(path, "stations", "must be a non-empty list of stations");
  HandEyeStations out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = "stations[" + std::to_string(i) + "].";
    if (!list[i].IsMap())
      detail::fail(path, "stations[" + std::to_string(i) + "]", "not a mapping");
    out.base_T_flange.push_back(
        detail::pose_of(list[i]["base_T_flange"], path, at + "base_T_flange"));
    out.sensor_T_target.push_back(
        detail::pose_of(list[i]["sensor_T_target"], path, at + "sensor_T_target"));
  }
  return out;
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
