// Calibration files (<parallax/calib/files.hpp>): files written by the real tools
// (OpenCV's FileStorage from python3-opencv, ROS camera_calibration's layout; written by the
// fixture tests/calib/tool_files.py), OpenCV's stereo convention X_r = R·X_l + T checked
// against a rig built here independently, round trips, OpenCV reading our files, the two
// files of OpenCV's stereo_calib sample with the unit of T, ROS stereo pairs, the real files of
// ../shared/real when that folder exists, and every bad-input case giving FileError naming the
// file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "parallax/calib/files.hpp"
#include "parallax/calib/hand_eye.hpp"
#ifdef PARALLAX_TEST_ROS2
#include "parallax/ros2/convert.hpp"
#endif

namespace {

using namespace parallax;
using namespace parallax::calib;

const std::string kDir = PARALLAX_CALIB_DIR;

std::string tool_file(const std::string& name) {
  const std::string p = kDir + "/" + name;
  if (!std::filesystem::exists(p)) return "";
  return p;
}

#define REQUIRE_TOOL_FILE(var, name)       \
  const std::string var = tool_file(name); \
  if (var.empty()) GTEST_SKIP() << name << " not written (python3-opencv missing?)";

/// A scratch file with `text`.
std::string scratch(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(kDir + "/scratch");
  const std::string p = kDir + "/scratch/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// The rig tool_files.py describes, built here from its sensor-frame description: centres at
/// x = ∓0.06, left turned +15° about y, right −15° about y and then 0.5° about its own z.
StereoRig<double> expected_rig() {
  const double th = 15 * M_PI / 180;
  Pose<double> s_T_l = Pose<double>::Identity(), s_T_r = Pose<double>::Identity();
  s_T_l.linear() = Eigen::AngleAxisd(th, Vec3<double>::UnitY()).toRotationMatrix();
  s_T_l.translation() = Vec3<double>(-0.06, 0, 0);
  s_T_r.linear() = (Eigen::AngleAxisd(-th, Vec3<double>::UnitY()) *
                    Eigen::AngleAxisd(0.5 * M_PI / 180, Vec3<double>::UnitZ()))
                       .toRotationMatrix();
  s_T_r.translation() = Vec3<double>(0.06, 0, 0);
  return StereoRig<double>::from_extrinsics(s_T_l.inverse(Eigen::Isometry),
                                            s_T_r.inverse(Eigen::Isometry));
}

void expect_c270(const PinholeCamera<double>& c, double tol) {
  EXPECT_NEAR(c.fx, 408.93022, tol);
  EXPECT_NEAR(c.fy, 408.45085, tol);
  EXPECT_NEAR(c.cx, 162.62803, tol);
  EXPECT_NEAR(c.cy, 118.941, tol);
  EXPECT_EQ(c.width, 320);
  EXPECT_EQ(c.height, 240);
  ASSERT_TRUE(c.distortion.has_value());
  EXPECT_NEAR(c.distortion->k1, -0.01386, tol);
  EXPECT_NEAR(c.distortion->k2, 0.1752, tol);
  EXPECT_NEAR(c.distortion->p1, -0.00125, tol);
  EXPECT_NEAR(c.distortion->p2, -0.00132, tol);
  EXPECT_NEAR(c.distortion->k3, 0.0, tol);
}

TEST(CalibFiles, ReadsOpenCvFileStorageCameraAsOpenCvWroteIt) {
  REQUIRE_TOOL_FILE(path, "opencv_camera.yml");
  expect_c270(load_camera(path), 1e-12);
}

TEST(CalibFiles, ReadsRosCameraInfoInCameraCalibrationsLayout) {
  REQUIRE_TOOL_FILE(path, "ros_camera.yaml");
  expect_c270(load_camera(path), 1e-9);  // camera_calibration prints 5 and 6 decimals
}

// OpenCV's convention: R, T take a point from the left camera frame to the right one,
// X_r = R·X_l + T. The loaded rig equals the rig built here from the sensor-frame description
// (mid-baseline origin, x along the baseline, z the mean optical axis) to 1e-12, and maps
// points as R, T do.
TEST(CalibFiles, ReadsOpenCvStereoWithItsConventionIntoTheMidBaselineFrame) {
  REQUIRE_TOOL_FILE(path, "opencv_stereo.yml");
  const StereoCalibration s = load_stereo(path);
  expect_c270(s.left, 1e-12);
  EXPECT_NEAR(s.right.fx, 410.5, 1e-12);
  EXPECT_NEAR(s.right.distortion->k3, 0.01, 1e-15);
  const StereoRig<double> want = expected_rig();
  EXPECT_LT((s.rig.left_T_sensor.matrix() - want.left_T_sensor.matrix()).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_LT((s.rig.right_T_sensor.matrix() - want.right_T_sensor.matrix()).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_NEAR(s.rig.baseline(), 0.12, 1e-12);
  // A point in the left frame, through the loaded rig, against R·X + T from the sensor-frame
  // description: R = r_R_s · s_R_l, T = r_R_s · (c_l − c_r).
  const Pose<double> right_T_left =
      s.rig.right_T_sensor * s.rig.left_T_sensor.inverse(Eigen::Isometry);
  const Pose<double> s_T_l = want.left_T_sensor.inverse(Eigen::Isometry),
                     s_T_r = want.right_T_sensor.inverse(Eigen::Isometry);
  const Mat3<double> r = s_T_r.linear().transpose() * s_T_l.linear();
  const Vec3<double> t = s_T_r.linear().transpose() * (s_T_l.translation() - s_T_r.translation());
  const Vec3<double> x_l(0.03, -0.02, 0.4);
  EXPECT_LT((right_T_left * x_l - (r * x_l + t)).norm(), 1e-12);
}

TEST(CalibFiles, ReadsM1M2NamesAndNoImageSizeAsUnbounded) {
  REQUIRE_TOOL_FILE(path, "opencv_stereo_m.yml");
  const StereoCalibration s = load_stereo(path);
  EXPECT_EQ(s.left.width, 0);
  EXPECT_EQ(s.right.height, 0);
  EXPECT_NEAR(s.left.fx, 408.93022, 1e-12);
}

// An ideal rig is exactly StereoRig's own: parallel (R = I, T = (−b, 0, 0)) and verged.
TEST(CalibFiles, AnIdealRigIsStereoRigsParallelOrVerged) {
  const StereoRig<double> p = rig_from_opencv(Mat3<double>::Identity(), Vec3<double>(-0.1, 0, 0));
  const StereoRig<double> want_p = StereoRig<double>::parallel(0.1);
  EXPECT_LT((p.left_T_sensor.matrix() - want_p.left_T_sensor.matrix()).cwiseAbs().maxCoeff(),
            1e-15);
  EXPECT_LT((p.right_T_sensor.matrix() - want_p.right_T_sensor.matrix()).cwiseAbs().maxCoeff(),
            1e-15);
  const StereoRig<double> v = StereoRig<double>::verged(0.12, 0.3);
  const Pose<double> r_T_l = v.right_T_sensor * v.left_T_sensor.inverse(Eigen::Isometry);
  const StereoRig<double> back = rig_from_opencv(r_T_l.linear(), r_T_l.translation());
  EXPECT_LT((back.left_T_sensor.matrix() - v.left_T_sensor.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((back.right_T_sensor.matrix() - v.right_T_sensor.matrix()).cwiseAbs().maxCoeff(),
            1e-14);
}

TEST(CalibFiles, CamerasStereoPairsAndHandEyeRoundTripExactly) {
  const PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
  for (CameraFormat f : {CameraFormat::ros, CameraFormat::opencv}) {
    const std::string p =
        kDir + (f == CameraFormat::ros ? "/scratch/ours_ros.yaml" : "/scratch/ours_opencv.yml");
    std::filesystem::create_directories(kDir + "/scratch");
    save_camera(p, cam, f);
    const PinholeCamera<double> back = load_camera(p);
    EXPECT_EQ(back.fx, cam.fx);
    EXPECT_EQ(back.cy, cam.cy);
    EXPECT_EQ(back.width, cam.width);
    EXPECT_EQ(back.distortion->k2, cam.distortion->k2);
    EXPECT_EQ(back.distortion->p2, cam.distortion->p2);
  }
  StereoCalibration s{cam, cam, expected_rig()};
  s.right.fx = 411.25;
  save_stereo(kDir + "/scratch/ours_stereo.yml", s);
  const StereoCalibration b = load_stereo(kDir + "/scratch/ours_stereo.yml");
  EXPECT_EQ(b.right.fx, 411.25);
  EXPECT_LT((b.rig.left_T_sensor.matrix() - s.rig.left_T_sensor.matrix()).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_LT((b.rig.right_T_sensor.matrix() - s.rig.right_T_sensor.matrix()).cwiseAbs().maxCoeff(),
            1e-12);
  Pose<double> he = Pose<double>::Identity();
  he.linear() = Eigen::AngleAxisd(0.7, Vec3<double>(1, 2, 3).normalized()).toRotationMatrix();
  he.translation() = Vec3<double>(0.01, -0.02, 0.105);
  save_hand_eye(kDir + "/scratch/hand_eye.yaml", he);
  EXPECT_LT(
      (load_hand_eye(kDir + "/scratch/hand_eye.yaml").matrix() - he.matrix()).cwiseAbs().maxCoeff(),
      1e-15);
}

// OpenCV's FileStorage reads the files we write: K and R as we wrote them.
TEST(CalibFiles, OpenCvReadsTheFilesWeWrite) {
  if (!std::filesystem::exists(kDir + "/opencv_camera.yml"))
    GTEST_SKIP() << "python3-opencv missing";
  std::filesystem::create_directories(kDir + "/scratch");
  const PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
  save_camera(kDir + "/scratch/for_cv.yml", cam, CameraFormat::opencv);
  save_stereo(kDir + "/scratch/for_cv_stereo.yml", StereoCalibration{cam, cam, expected_rig()});
  const std::string cmd =
      std::string(PARALLAX_PYTHON3) +
      " -c \"import cv2,sys; d=sys.argv[1]; "
      "f=cv2.FileStorage(d+'/for_cv.yml',0); k=f.getNode('camera_matrix').mat(); "
      "g=cv2.FileStorage(d+'/for_cv_stereo.yml',0); r=g.getNode('R').mat(); "
      "t=g.getNode('T').mat(); "
      "print('%.17g %.17g %d %.17g %.17g %.17g' % (k[0,0], k[1,2], "
      "int(f.getNode('image_width').real()), "
      "r[0,2], r[2,0], t[0,0]))\" " +
      kDir + "/scratch";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  double fx = 0, cy = 0, r02 = 0, r20 = 0, t0 = 0;
  int w = 0;
  const int n = std::fscanf(p, "%lf %lf %d %lf %lf %lf", &fx, &cy, &w, &r02, &r20, &t0);
  ASSERT_EQ(pclose(p), 0);
  ASSERT_EQ(n, 6);
  EXPECT_EQ(fx, cam.fx);
  EXPECT_EQ(cy, cam.cy);
  EXPECT_EQ(w, 320);
  const StereoRig<double> rig = expected_rig();
  const Pose<double> r_T_l = rig.right_T_sensor * rig.left_T_sensor.inverse(Eigen::Isometry);
  EXPECT_NEAR(r02, r_T_l.linear()(0, 2), 1e-15);
  EXPECT_NEAR(r20, r_T_l.linear()(2, 0), 1e-15);
  EXPECT_NEAR(t0, r_T_l.translation().x(), 1e-15);
}

/// Runs `load` and expects FileError whose message names `path` and `key` (and `what`).
template <class F>
void expect_file_error(F load, const std::string& path, const std::string& key,
                       const std::string& what) {
  try {
    load();
    ADD_FAILURE() << "no FileError for " << path << " (" << key << ")";
  } catch (const FileError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

const char* kGoodRos =
    "image_width: 320\nimage_height: 240\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
    "  data: [400, 0, 160, 0, 400, 120, 0, 0, 1]\ndistortion_model: plumb_bob\n"
    "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0, 0, 0, 0, 0]\n";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(CalibFileErrors, AGoodFileLoadsSoEachCaseBelowIsTheChangeItMakes) {
  EXPECT_NO_THROW(load_camera(scratch("good.yaml", kGoodRos)));
}

TEST(CalibFileErrors, AFileThatIsNotThere) {
  const std::string p = kDir + "/scratch/not_there.yaml";
  expect_file_error([&] { load_camera(p); }, p, "", "cannot open");
  expect_file_error([&] { load_stereo(p); }, p, "", "cannot open");
  expect_file_error([&] { load_hand_eye(p); }, p, "", "cannot open");
}

TEST(CalibFileErrors, NotYaml) {
  const std::string p = scratch("bad_yaml.yaml", "camera_matrix: [1, 2\nimage_width: {\n");
  expect_file_error([&] { load_camera(p); }, p, "", "not valid YAML");
}

TEST(CalibFileErrors, AMissingKey) {
  const std::string p =
      scratch("missing.yaml", replaced(kGoodRos, "camera_matrix:", "camera_matrx:"));
  expect_file_error([&] { load_camera(p); }, p, "camera_matrix", "missing");
  const std::string q = scratch("missing_w.yaml", replaced(kGoodRos, "image_width: 320\n", ""));
  expect_file_error([&] { load_camera(q); }, q, "image_width", "missing");
}

TEST(CalibFileErrors, AMatrixOfTheWrongSize) {
  const std::string p = scratch(
      "size.yaml",
      replaced(kGoodRos, "  rows: 3\n  cols: 3\n  data: [400, 0, 160, 0, 400, 120, 0, 0, 1]",
               "  rows: 2\n  cols: 3\n  data: [400, 0, 160, 0, 400, 120]"));
  expect_file_error([&] { load_camera(p); }, p, "camera_matrix", "must be 3 x 3");
  const std::string q =
      scratch("count.yaml", replaced(kGoodRos, "data: [0, 0, 0, 0, 0]", "data: [0, 0, 0]"));
  expect_file_error([&] { load_camera(q); }, q, "distortion_coefficients", "rows x cols");
}

TEST(CalibFileErrors, ANonFiniteFocalLength) {
  const std::string p = scratch("nan.yaml", replaced(kGoodRos, "[400, 0, 160", "[.nan, 0, 160"));
  expect_file_error([&] { load_camera(p); }, p, "camera_matrix", "non-finite");
  const std::string q = scratch("inf.yml", std::string("%YAML:1.0\n---\n") +
                                               replaced(kGoodRos, "0, 400, 120", "0, .Inf, 120"));
  expect_file_error([&] { load_camera(q); }, q, "camera_matrix", "non-finite");
}

TEST(CalibFileErrors, ANonPositiveFocalLength) {
  const std::string p = scratch("neg.yaml", replaced(kGoodRos, "[400, 0, 160", "[-400, 0, 160"));
  expect_file_error([&] { load_camera(p); }, p, "camera_matrix", "fx");
  const std::string q = scratch("zero.yaml", replaced(kGoodRos, "0, 400, 120", "0, 0, 120"));
  expect_file_error([&] { load_camera(q); }, q, "camera_matrix", "fy");
}

TEST(CalibFileErrors, AnUnknownDistortionModel) {
  const std::string p = scratch("model.yaml", replaced(kGoodRos, "plumb_bob", "kannala_brandt"));
  expect_file_error([&] { load_camera(p); }, p, "distortion_model", "kannala_brandt");
  const std::string f = scratch("fisheye5.yaml", replaced(kGoodRos, "plumb_bob", "equidistant"));
  expect_file_error([&] { load_camera(f); }, f, "distortion_coefficients", "4 coefficients");
  const std::string r =
      scratch("rational5.yaml", replaced(kGoodRos, "plumb_bob", "rational_polynomial"));
  expect_file_error([&] { load_camera(r); }, r, "distortion_coefficients", "8 coefficients");
  const std::string q =
      scratch("rational.yaml", replaced(replaced(kGoodRos, "cols: 5", "cols: 8"), "[0, 0, 0, 0, 0]",
                                        "[0, 0, 0, 0, 0, 0.1, 0, 0]"));
  expect_file_error([&] { load_camera(q); }, q, "distortion_coefficients", "plumb_bob");
}

std::string stereo_text(const std::string& r) {
  return std::string("%YAML:1.0\n---\n") +
         "K1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [400, 0, 160, 0, 400, "
         "120, 0, 0, 1]\n"
         "D1: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [0, 0, 0, 0, 0]\n"
         "K2: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [400, 0, 160, 0, 400, "
         "120, 0, 0, 1]\n"
         "D2: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [0, 0, 0, 0, 0]\n"
         "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: " +
         r +
         "\n"
         "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [-0.1, 0, 0]\n";
}

TEST(CalibFileErrors, AnRThatIsNotARotation) {
  EXPECT_NO_THROW(
      load_stereo(scratch("stereo_ok.yml", stereo_text("[1, 0, 0, 0, 1, 0, 0, 0, 1]"))));
  const std::string p =
      scratch("stereo_scaled.yml", stereo_text("[1.00001, 0, 0, 0, 1, 0, 0, 0, 1]"));
  expect_file_error([&] { load_stereo(p); }, p, "R", "R^T R - I");
  const std::string q = scratch("stereo_mirror.yml", stereo_text("[1, 0, 0, 0, 1, 0, 0, 0, -1]"));
  expect_file_error([&] { load_stereo(q); }, q, "R", "det R");
  const std::string h = scratch(
      "he_mirror.yaml",
      "flange_T_sensor:\n  rotation: [-1, 0, 0, 0, 1, 0, 0, 0, 1]\n  translation: [0, 0, 0.1]\n");
  expect_file_error([&] { load_hand_eye(h); }, h, "flange_T_sensor.rotation", "det R");
}

TEST(CalibFileErrors, AHandEyeFileWithoutItsTranslation) {
  const std::string h =
      scratch("he_missing.yaml", "flange_T_sensor:\n  rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n");
  expect_file_error([&] { load_hand_eye(h); }, h, "flange_T_sensor.translation", "missing");
}

// Nothing is half-loaded: a failed load leaves what the caller had untouched.
TEST(CalibFileErrors, AFailedLoadChangesNothing) {
  PinholeCamera<double> cam = load_camera(scratch("good2.yaml", kGoodRos));
  const std::string p = scratch("neg2.yaml", replaced(kGoodRos, "[400, 0, 160", "[-400, 0, 160"));
  EXPECT_THROW(cam = load_camera(p), FileError);
  EXPECT_EQ(cam.fx, 400);
  EXPECT_EQ(cam.width, 320);
}

// ---- Stereo files as labs have them ------------------------------------------------------

double rig_difference(const StereoRig<double>& a, const StereoRig<double>& b) {
  return std::max((a.left_T_sensor.matrix() - b.left_T_sensor.matrix()).cwiseAbs().maxCoeff(),
                  (a.right_T_sensor.matrix() - b.right_T_sensor.matrix()).cwiseAbs().maxCoeff());
}

// stereo_calib.cpp's two files, T in millimetres, 8-coefficient rational vectors.
TEST(CalibStereoFiles, TheTwoFilesOfStereoCalibWithTheUnitOfT) {
  REQUIRE_TOOL_FILE(intr, "intrinsics.yml");
  REQUIRE_TOOL_FILE(extr, "extrinsics.yml");
  const StereoCalibration s = load_stereo(intr, extr, 0.001);
  EXPECT_LT(rig_difference(s.rig, expected_rig()), 1e-12);
  EXPECT_NEAR(s.rig.baseline(), 0.12, 1e-12);
  ASSERT_TRUE(s.left.distortion.has_value());
  EXPECT_EQ(s.left.distortion->k6, -0.9257);
  EXPECT_EQ(s.right.distortion->k6, -1.7445);
  EXPECT_EQ(s.left.distortion->opencv_size(), 8);
  EXPECT_EQ(s.left.width, 0);  // stereo_calib.cpp stores no image size
  // In metres the same file says 120 m: refused, and the message says what to give.
  expect_file_error([&] { load_stereo(intr, extr, 1.0); }, extr, "T", "metres_per_unit");
  expect_file_error([&] { load_stereo(intr, extr, 1e-7); }, extr, "T", "outside [0.001, 3] m");
  expect_file_error([&] { load_stereo(intr, extr, -1.0); }, extr, "T", "metres_per_unit");
  expect_file_error([&] { load_stereo(intr, extr, NAN); }, extr, "T", "metres_per_unit");
  // The intrinsics file given twice: no R in it, and the error names that file.
  expect_file_error([&] { load_stereo(intr, intr, 0.001); }, intr, "R", "missing");
}

TEST(CalibStereoFiles, TAsAPlainListAndTheOneFileFormWithAUnit) {
  const std::string text = stereo_text("[1, 0, 0, 0, 1, 0, 0, 0, 1]");
  const std::string seq = scratch(
      "stereo_seq.yml",
      replaced(text, "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [-0.1, 0, 0]",
               "T: [-100, 0, 0]"));
  const StereoCalibration s = load_stereo(seq, 0.001);
  EXPECT_NEAR(s.rig.baseline(), 0.1, 1e-15);
  EXPECT_LT(rig_difference(s.rig, StereoRig<double>::parallel(0.1)), 1e-15);
  expect_file_error([&] { load_stereo(seq); }, seq, "T", "100 units = 100 m");
  const std::string two =
      scratch("stereo_seq2.yml", replaced(text, "[-0.1, 0, 0]\n", "[-0.1, 0]\n"));
  expect_file_error([&] { load_stereo(two); }, two, "T", "rows x cols");
  const std::string bad = scratch(
      "stereo_seq_bad.yml",
      replaced(text, "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [-0.1, 0, 0]",
               "T: [-0.1, zero, 0]"));
  expect_file_error([&] { load_stereo(bad); }, bad, "T", "not a number");
}

// A ROS camera_calibration pair whose rectification OpenCV's stereoRectify computed from the
// rig the fixture describes: the loaded rig is that rig, to the 5–8 digits the layout prints.
TEST(CalibStereoFiles, ARosPairIsTheRigOpenCvRectified) {
  REQUIRE_TOOL_FILE(left, "ros_left.yaml");
  REQUIRE_TOOL_FILE(right, "ros_right.yaml");
  const StereoCalibration s = load_stereo_ros(left, right);
  EXPECT_LT(rig_difference(s.rig, expected_rig()), 2e-6);
  EXPECT_NEAR(s.rig.baseline(), 0.12, 2e-6);
  expect_c270(s.left, 1e-9);
  EXPECT_NEAR(s.right.fx, 410.5, 1e-9);
  EXPECT_NEAR(s.right.distortion->k3, 0.01, 1e-9);
  // Swapped files: the left one must have Tx = 0.
  expect_file_error([&] { load_stereo_ros(right, left); }, right, "projection_matrix",
                    "right camera");
}

TEST(CalibStereoFiles, ARosPairsBadCasesNameTheFileAndKey) {
  REQUIRE_TOOL_FILE(left, "ros_left.yaml");
  REQUIRE_TOOL_FILE(right, "ros_right.yaml");
  std::ifstream in(right);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A rectification matrix that is no rotation even to 1e-5.
  const std::string r = scratch("ros_right_r.yaml", replaced(text, "0.96588905", "0.97588905"));
  expect_file_error([&] { load_stereo_ros(left, r); }, r, "rectification_matrix", "rotation");
  // A projection matrix that is not a rectified camera's.
  const std::string p = scratch("ros_right_p.yaml", replaced(text, "0.     ,   1.     ,   0.     ]",
                                                             "0.     ,   1.     ,   5.     ]"));
  expect_file_error([&] { load_stereo_ros(left, p); }, p, "projection_matrix", "last row");
  // Tx = 0 in the right file too: no baseline.
  const std::string z = scratch("ros_right_z.yaml", replaced(text, "-53.4109", "0."));
  expect_file_error([&] { load_stereo_ros(left, z); }, z, "projection_matrix", "baseline");
  // The same layout in millimetres (Tx = −f′·B with B in mm): refused by the baseline range.
  const std::string mm = scratch("ros_right_mm.yaml", replaced(text, "-53.4109", "-53410.9"));
  expect_file_error([&] { load_stereo_ros(left, mm); }, mm, "projection_matrix", "outside");
}

TEST(CalibStereoFiles, RationalPrismTiltAndFisheyeCamerasRoundTrip) {
  const double c[14] = {-0.31, 0.12,   0.001,   -0.0006, -0.02,  0.05,  0.01,
                        0.004, 0.0021, -0.0004, -0.0017, 0.0003, 0.012, -0.008};
  for (int n : {8, 12, 14}) {
    PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
    cam.distortion = BrownConrady<double>::from_opencv(c, n);
    const std::string o = scratch("cam_opencv_" + std::to_string(n) + ".yml", "");
    save_camera(o, cam, CameraFormat::opencv);
    const PinholeCamera<double> back = load_camera(o);
    for (int i = 0; i < 14; ++i) EXPECT_EQ(back.distortion->opencv(i), cam.distortion->opencv(i));
    const std::string r = scratch("cam_ros_" + std::to_string(n) + ".yaml", "");
    if (n == 8) {
      save_camera(r, cam, CameraFormat::ros);
      std::ifstream in(r);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      EXPECT_NE(text.find("distortion_model: rational_polynomial"), std::string::npos);
      EXPECT_EQ(load_camera(r).distortion->k6, 0.004);
    } else {
      EXPECT_THROW(save_camera(r, cam, CameraFormat::ros), std::invalid_argument);
    }
  }
  PinholeCamera<double> fish = PinholeCamera<double>::logitech_c270();
  fish.distortion.reset();
  fish.fisheye = Equidistant<double>{0.031, -0.012, 0.0043, -0.0011};
  for (CameraFormat f : {CameraFormat::ros, CameraFormat::opencv}) {
    const std::string p = scratch(f == CameraFormat::ros ? "fish.yaml" : "fish.yml", "");
    save_camera(p, fish, f);
    const PinholeCamera<double> back = load_camera(p);
    ASSERT_TRUE(back.fisheye.has_value());
    EXPECT_FALSE(back.distortion.has_value());
    EXPECT_EQ(back.fisheye->k4, -0.0011);
  }
  StereoCalibration s{fish, fish, StereoRig<double>::verged(0.12, 0.2)};
  const std::string sp = scratch("fish_stereo.yml", "");
  save_stereo(sp, s);
  const StereoCalibration sb = load_stereo(sp);
  EXPECT_TRUE(sb.left.fisheye.has_value() && sb.right.fisheye.has_value());
  EXPECT_LT(rig_difference(sb.rig, s.rig), 1e-12);
  s.right = PinholeCamera<double>::logitech_c270();
  EXPECT_THROW(save_stereo(sp, s), std::invalid_argument);
}

// ---- The real files of ../shared/real (written by other people; see its PROVENANCE.md) ----

#define REQUIRE_REAL_FILE(var, name)                                   \
  const std::string var = std::string(PARALLAX_REAL_DIR) + "/" + name; \
  if (!std::filesystem::exists(var))                                   \
    GTEST_SKIP() << var << " not found: the shared real files are not beside this clone";

// TheDarkPhoenix/HexapodStereovision's stereo_calib.cpp output: 14-coefficient vectors with
// k6, T in chessboard squares (|T| = 7.1376) whose size was not recorded.
TEST(CalibRealFiles, AStereoCalibPairWithFourteenCoefficientsAndTInSquares) {
  REQUIRE_REAL_FILE(intr, "calib/thedarkphoenix_hexapod_intrinsics.yml");
  REQUIRE_REAL_FILE(extr, "calib/thedarkphoenix_hexapod_extrinsics.yml");
  expect_file_error([&] { load_stereo(intr, extr, 1.0); }, extr, "T", "7.137");
  const StereoCalibration s = load_stereo(intr, extr, 0.025);  // were the squares 25 mm
  const double squares = std::sqrt(7.1373723983390196 * 7.1373723983390196 +
                                   0.011632815733784030 * 0.011632815733784030 +
                                   0.050933374348946348 * 0.050933374348946348);  // |T|
  EXPECT_NEAR(s.rig.baseline(), squares * 0.025, 1e-12);
  EXPECT_NEAR(s.left.fx, 637.34782461382213, 1e-12);
  EXPECT_NEAR(s.right.cy, 257.93062162130525, 1e-12);
  EXPECT_EQ(s.left.distortion->k6, -9.2566083569128121e-01);
  EXPECT_EQ(s.right.distortion->k1, 1.3548059374199758e-01);
  // Against the file's own R and T, and against its rectification: R1, R2 from the same
  // stereoRectify make the two optical rows equal, so a point maps to one row in P1 and P2.
  const YAML::Node e = YAML::LoadFile(extr);
  const auto mat = [&](const char* key, int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows * cols; ++i) m(i / cols, i % cols) = e[key]["data"][i].as<double>();
    return m;
  };
  const Pose<double> right_T_left =
      s.rig.right_T_sensor * s.rig.left_T_sensor.inverse(Eigen::Isometry);
  EXPECT_LT((right_T_left.linear() - mat("R", 3, 3)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((right_T_left.translation() - 0.025 * mat("T", 3, 1)).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd r1 = mat("R1", 3, 3), r2 = mat("R2", 3, 3);
  const Eigen::MatrixXd p1 = mat("P1", 3, 4), p2 = mat("P2", 3, 4);
  for (const Vec3<double>& x_l : {Vec3<double>(0.1, -0.05, 1.0), Vec3<double>(-0.2, 0.1, 2.5)}) {
    // P1, P2 are in the file's units (squares): rectified left and right points in squares.
    // P2 maps the rectified left frame into the right image (OpenCV's and ROS's convention);
    // the right camera's own point, rotated by R2, must land on the same pixel.
    const Vec3<double> xl = r1 * (x_l / 0.025);
    const Vec3<double> xr = r2 * ((right_T_left * x_l) / 0.025);
    const Eigen::Vector3d ul = p1 * xl.homogeneous(), ur = p2 * xl.homogeneous();
    const Eigen::Vector3d ur_own = p2.leftCols<3>() * xr;
    EXPECT_NEAR(ul.y() / ul.z(), ur.y() / ur.z(), 1e-9);
    EXPECT_NEAR(ur.x() / ur.z(), ur_own.x() / ur_own.z(), 1e-6);
    EXPECT_NEAR(ur.y() / ur.z(), ur_own.y() / ur_own.z(), 1e-6);
  }
}

// hyaguchijsk/ps4eye_tegra's ROS camera_calibration pair: baseline −Tx / f′ = 0.080181 m.
TEST(CalibRealFiles, ARosCameraCalibrationStereoPair) {
  REQUIRE_REAL_FILE(left, "calib/ps4eye_left.yaml");
  REQUIRE_REAL_FILE(right, "calib/ps4eye_right.yaml");
  const StereoCalibration s = load_stereo_ros(left, right);
  EXPECT_NEAR(s.rig.baseline(), 34.364882 / 428.591565, 1e-9);
  EXPECT_NEAR(s.left.fx, 425.075706, 1e-12);
  EXPECT_NEAR(s.right.fy, 424.168846, 1e-12);
  EXPECT_EQ(s.left.width, 640);
  EXPECT_EQ(s.left.height, 400);
  // The rectification property, computed from the files' R1, R2, P1, P2 read here: a point
  // seen through the loaded rig lands on the same row of both rectified images, and its
  // disparity is f′·B / Z.
  const auto mat = [](const std::string& path, const char* key, int rows, int cols) {
    const YAML::Node n = YAML::LoadFile(path);
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows * cols; ++i) m(i / cols, i % cols) = n[key]["data"][i].as<double>();
    return m;
  };
  const Eigen::MatrixXd r1 = mat(left, "rectification_matrix", 3, 3);
  const Eigen::MatrixXd r2 = mat(right, "rectification_matrix", 3, 3);
  const Eigen::MatrixXd p1 = mat(left, "projection_matrix", 3, 4);
  const Eigen::MatrixXd p2 = mat(right, "projection_matrix", 3, 4);
  const Pose<double> right_T_left =
      s.rig.right_T_sensor * s.rig.left_T_sensor.inverse(Eigen::Isometry);
  for (const Vec3<double>& x_l : {Vec3<double>(0.1, -0.05, 1.0), Vec3<double>(-0.3, 0.2, 2.0)}) {
    // P2 maps the rectified left frame into the right image (ROS's CameraInfo definition);
    // the right camera's own point, rotated by R2, must land on the same pixel.
    const Eigen::Vector3d xl = r1 * x_l, xr = r2 * (right_T_left * x_l);
    const Eigen::Vector3d ul = p1 * xl.homogeneous(), ur = p2 * xl.homogeneous();
    const Eigen::Vector3d ur_own = p2.leftCols<3>() * xr;
    EXPECT_NEAR(ul.y() / ul.z(), ur.y() / ur.z(), 1e-9);
    EXPECT_NEAR(ul.x() / ul.z() - ur.x() / ur.z(), 34.364882 / xl.z(), 1e-9);
    // The files' rotations are printed to 6 decimals, hence the loose bound.
    EXPECT_NEAR(ur.x() / ur.z(), ur_own.x() / ur_own.z(), 1e-3);
    EXPECT_NEAR(ur.y() / ur.z(), ur_own.y() / ur_own.z(), 1e-3);
  }
}

#ifdef PARALLAX_TEST_ROS2
// The same real file as the CameraInfo a ROS driver publishes from it: camera_info_manager
// copies image_width/height, camera_matrix, distortion_model, distortion_coefficients,
// rectification_matrix, projection_matrix, binning and roi into sensor_msgs/CameraInfo field
// by field. ros2::camera_from must give the file's numbers (printed in it) and the camera
// load_stereo_ros reads.
TEST(CalibRealFiles, ARosCameraCalibrationFileAsCameraInfo) {
  REQUIRE_REAL_FILE(left, "calib/ps4eye_left.yaml");
  REQUIRE_REAL_FILE(right, "calib/ps4eye_right.yaml");
  const StereoCalibration s = load_stereo_ros(left, right);
  for (const std::string& path : {left, right}) {
    const YAML::Node n = YAML::LoadFile(path);
    ros2::msg::CameraInfo m{};
    m.width = n["image_width"].as<std::uint32_t>();
    m.height = n["image_height"].as<std::uint32_t>();
    std::string model = n["distortion_model"].as<std::string>();
    m.distortion_model = model.data();
    std::vector<double> d;
    for (const YAML::Node& v : n["distortion_coefficients"]["data"]) d.push_back(v.as<double>());
    m.d = {static_cast<std::uint32_t>(d.size()), static_cast<std::uint32_t>(d.size()), d.data(),
           false};
    for (int i = 0; i < 9; ++i) m.k[i] = n["camera_matrix"]["data"][i].as<double>();
    for (int i = 0; i < 9; ++i) m.r[i] = n["rectification_matrix"]["data"][i].as<double>();
    for (int i = 0; i < 12; ++i) m.p[i] = n["projection_matrix"]["data"][i].as<double>();
    m.binning_x = n["binning_x"].as<std::uint32_t>();
    m.binning_y = n["binning_y"].as<std::uint32_t>();
    m.roi.x_offset = n["roi"]["x_offset"].as<std::uint32_t>();
    m.roi.y_offset = n["roi"]["y_offset"].as<std::uint32_t>();
    m.roi.width = n["roi"]["width"].as<std::uint32_t>();
    m.roi.height = n["roi"]["height"].as<std::uint32_t>();
    m.roi.do_rectify = n["roi"]["do_rectify"].as<bool>();
    PinholeCamera<double> cam;
    const ros2::SampleCheck c = ros2::camera_from(m, cam);
    ASSERT_TRUE(c.ok()) << path << ": " << c.what;
    const PinholeCamera<double>& ref = path == left ? s.left : s.right;
    EXPECT_EQ(cam.fx, ref.fx);
    EXPECT_EQ(cam.cy, ref.cy);
    EXPECT_EQ(cam.width, 640);
    EXPECT_EQ(cam.height, 400);
    ASSERT_TRUE(cam.distortion.has_value());
    EXPECT_EQ(cam.distortion->k2, d[1]);
    for (const Vec2<double>& xy : {Vec2<double>(0.2, -0.15), Vec2<double>(-0.4, 0.3)})
      EXPECT_EQ(cam.to_pixel(xy), ref.to_pixel(xy)) << path;
  }
  // The left file's own numbers, as printed in it.
  const YAML::Node n = YAML::LoadFile(left);
  EXPECT_EQ(n["camera_matrix"]["data"][0].as<double>(), 425.075706);
  EXPECT_EQ(s.left.fx, 425.075706);
  EXPECT_EQ(s.left.distortion->p2, 0.001781);
}
#endif

// ---- Hand-eye: the stations file, and the solver against cv2.calibrateHandEye ------------

/// X from a line "label r00 ... r22 tx ty tz" of opencv_hand_eye.py's output.
Pose<double> opencv_x(const std::string& path, const std::string& label) {
  std::ifstream in(path);
  std::string word;
  while (in >> word) {
    Pose<double> x = Pose<double>::Identity();
    double v[12];
    for (double& d : v) in >> d;
    if (word != label) continue;
    x.linear() << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    x.translation() = Vec3<double>(v[9], v[10], v[11]);
    return x;
  }
  ADD_FAILURE() << label << " not in " << path;
  return Pose<double>::Identity();
}

#define REQUIRE_HAND_EYE_FILE(var, name)                                   \
  const std::string var = std::string(PARALLAX_HAND_EYE_DIR) + "/" + name; \
  if (!std::filesystem::exists(var))                                       \
    GTEST_SKIP() << name << " not written (python3-opencv missing?)";

TEST(CalibHandEye, EqualsOpenCvsParkMartinOnNoisyStations) {
  for (const std::string set : {"exact", "noisy"}) {
    SCOPED_TRACE(set);
    REQUIRE_HAND_EYE_FILE(stations_path, "hand_eye_" + set + ".yaml");
    const std::string cv = std::string(PARALLAX_HAND_EYE_DIR) + "/hand_eye_" + set + "_opencv.txt";
    const HandEyeStations st = load_hand_eye_stations(stations_path);
    ASSERT_EQ(st.base_T_flange.size(), 12u);
    const HandEye he = solve_hand_eye(st.base_T_flange, st.sensor_T_target);
    const Pose<double> park = opencv_x(cv, "park"), tsai = opencv_x(cv, "tsai"),
                       truth = opencv_x(cv, "truth");
    const double to_park = (he.flange_T_sensor.matrix() - park.matrix()).cwiseAbs().maxCoeff();
    const double to_tsai = (he.flange_T_sensor.matrix() - tsai.matrix()).cwiseAbs().maxCoeff();
    const double to_truth = (he.flange_T_sensor.matrix() - truth.matrix()).cwiseAbs().maxCoeff();
    std::printf("hand-eye %s: |X - OpenCV Park| %.1e, |X - OpenCV Tsai| %.1e, |X - truth| %.1e\n",
                set.c_str(), to_park, to_tsai, to_truth);
    EXPECT_LT(to_park, 1e-9);
    if (set == "exact") {
      EXPECT_LT(to_truth, 1e-9);
    } else {
      // The noise moves X by far more than rounding: the agreement with Park is the method's,
      // not the data's (Tsai's solution of the same stations is farther).
      EXPECT_GT(to_tsai, 100 * to_park);
      EXPECT_LT(to_truth, 0.01);
    }
  }
}

TEST(CalibHandEye, AStationsFileWithABadStationNamesIt) {
  const std::string ok_pose = "{rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: [0, 0, 0.3]}";
  const std::string p = scratch("stations_bad.yaml", "stations:\n  - base_T_flange: " + ok_pose +
                                                         "\n    sensor_T_target: " + ok_pose +
                                                         "\n  - base_T_flange: " + ok_pose + "\n");
  expect_file_error([&] { load_hand_eye_stations(p); }, p, "stations[1].sensor_T_target",
                    "missing");
  const std::string q = scratch("stations_empty.yaml", "stations: []\n");
  expect_file_error([&] { load_hand_eye_stations(q); }, q, "stations", "non-empty");
  const std::string r = scratch(
      "stations_rot.yaml",
      "stations:\n  - base_T_flange: {rotation: [2, 0, 0, 0, 1, 0, 0, 0, 1], translation: [0, 0, "
      "0]}\n    sensor_T_target: " +
          ok_pose + "\n");
  expect_file_error([&] { load_hand_eye_stations(r); }, r, "stations[0].base_T_flange.rotation",
                    "not a rotation");
}

}  // namespace
