// Calibration files (<parallax/calib/files.hpp>): files written by the real tools
// (OpenCV's FileStorage from python3-opencv, ROS camera_calibration's layout; written by the
// fixture tests/calib/tool_files.py), OpenCV's stereo convention X_r = R·X_l + T checked
// against a rig built here independently, round trips, OpenCV reading our files, and every
// bad-input case giving FileError naming the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "parallax/calib/files.hpp"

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
  const std::string p = scratch("model.yaml", replaced(kGoodRos, "plumb_bob", "equidistant"));
  expect_file_error([&] { load_camera(p); }, p, "distortion_model", "equidistant");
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

}  // namespace
