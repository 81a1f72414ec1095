// The servo parameter file (calib/servo_params.hpp): a complete file read whole, with the rig
// from a stereo calibration OpenCV wrote; every missing key, unknown key, wrong kind and
// out-of-range value refused with the file, the key and the problem; a section the program
// does not read refused rather than ignored.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <parallax/calib/servo_params.hpp>
#include <string>

namespace {

using namespace parallax::calib;

const std::string kDir = PARALLAX_CALIB_DIR;

std::string write(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(kDir + "/scratch_params");
  const std::string p = kDir + "/scratch_params/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// A complete file; the rig is OpenCV's stereo calibration, relative to the file.
std::string complete(bool with_rig = true) {
  return std::string(R"(parallax_servo_params: 1
control:
  rate_hz: 500
  stale_timeout_s: 0.25
  min_points: 3
law:
  kind: proportional_integral
  gain: 0.8
  integral_gain: 0.05
filter:
  kind: ekf_coordinated_turn
  measurement_sigma_px: 5
  initial_variance_px2: 100
  max_missing_frames: 15
  linear_acceleration_px: 50
  angular_acceleration: 2
limits:
  max_linear_speed: 0.25
  max_angular_speed: 1.0
  max_linear_acceleration: 1.5
  max_angular_acceleration: 4.0
)") + (with_rig ? "rig:\n  calibration: ../opencv_stereo.yml\n" : "") +
         R"(topics:
  twist: /arm/servo/twist
  status: /parallax/status
  features: /parallax/features
  joint_states: /joint_states
frames:
  twist: camera_rig
)";
}

/// The message of the FileError `text` gives (with `sections`), or "accepted". Each test
/// writes its own file: ctest runs the tests of this program in parallel.
std::string refusal(const std::string& text, ServoParamSections sections = {}) {
  const std::string p = write(
      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".yaml", text);
  try {
    (void)load_servo_params(p, sections);
  } catch (const FileError& e) {
    std::string m = e.what();  // the path as FILE (no std::regex: it warns under ASan at -O1)
    for (std::size_t at = m.find(p); at != std::string::npos; at = m.find(p, at))
      m.replace(at, p.size(), "FILE");
    return m;
  }
  return "accepted";
}

std::string replaced(const std::string& from, const std::string& to, bool with_rig = true) {
  std::string s = complete(with_rig);
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::string replaced_in(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

bool have_opencv_stereo() { return std::filesystem::exists(kDir + "/opencv_stereo.yml"); }

TEST(ServoParams, ACompleteFileIsReadWhole) {
  if (!have_opencv_stereo()) GTEST_SKIP() << "opencv_stereo.yml not written (python3-opencv?)";
  const ServoParams p = load_servo_params(write("complete.yaml", complete()));
  EXPECT_EQ(p.rate_hz, 500);
  EXPECT_EQ(p.stale_timeout_s, 0.25);
  EXPECT_EQ(p.min_points, 3);
  EXPECT_EQ(p.law, ServoParams::Law::proportional_integral);
  EXPECT_EQ(p.gain, 0.8);
  EXPECT_EQ(p.integral_gain, 0.05);
  EXPECT_EQ(p.filter, ServoParams::Filter::ekf_coordinated_turn);
  EXPECT_EQ(p.measurement_sigma_px, 5);
  EXPECT_EQ(p.initial_variance_px2, 100);
  EXPECT_EQ(p.max_missing_frames, 15);
  EXPECT_EQ(p.linear_acceleration_px, 50);
  EXPECT_EQ(p.angular_acceleration, 2);
  EXPECT_TRUE(p.desired_px.empty());  // no goal read
  EXPECT_EQ(p.max_linear_speed, 0.25);
  EXPECT_EQ(p.max_angular_speed, 1.0);
  EXPECT_EQ(p.max_linear_acceleration, 1.5);
  EXPECT_EQ(p.max_angular_acceleration, 4.0);
  EXPECT_EQ(p.topics.twist, "/arm/servo/twist");
  EXPECT_EQ(p.topics.joint_states, "/joint_states");
  EXPECT_EQ(p.twist_frame, "camera_rig");
  ASSERT_TRUE(p.has_rig);
  // the rig is the one load_stereo reads from the same file
  const StereoCalibration direct = load_stereo(kDir + "/opencv_stereo.yml");
  EXPECT_EQ(p.rig.left.fx, direct.left.fx);
  EXPECT_TRUE(p.rig.rig.right_T_sensor.isApprox(direct.rig.right_T_sensor, 0));
}

TEST(ServoParams, EveryKeyIsRequired) {
  for (const char* key :
       {"  rate_hz: 500\n", "  stale_timeout_s: 0.25\n", "  min_points: 3\n", "  gain: 0.8\n",
        "  integral_gain: 0.05\n", "  max_angular_acceleration: 4.0\n",
        "  joint_states: /joint_states\n", "  twist: camera_rig\n"}) {
    const std::string r = refusal(replaced(key, "", false), {false});
    EXPECT_NE(r.find(": missing"), std::string::npos) << key << " → " << r;
  }
  EXPECT_EQ(refusal(replaced("  rate_hz: 500\n", "", false), {false}),
            "parallax::calib: FILE: control.rate_hz: missing");
  EXPECT_EQ(refusal(replaced("frames:\n  twist: camera_rig\n", "", false), {false}),
            "parallax::calib: FILE: frames: missing");
  EXPECT_EQ(refusal(replaced("parallax_servo_params: 1\n", "", false), {false}),
            "parallax::calib: FILE: parallax_servo_params: missing");
  // with a rig the program reads, a file without one is refused too
  EXPECT_EQ(refusal(complete(false)), "parallax::calib: FILE: rig: missing");
}

TEST(ServoParams, UnknownKeysAreRefusedNamingTheKnownOnes) {
  EXPECT_EQ(refusal(replaced("  gain: 0.8\n", "  gain: 0.8\n  gian: 0.9\n", false), {false}),
            "parallax::calib: FILE: law.gian: unknown key (law has: kind, gain, integral_gain)");
  EXPECT_EQ(refusal(complete(false) + "extras:\n  a: 1\n", {false}),
            "parallax::calib: FILE: extras: unknown key (the file has: parallax_servo_params, "
            "control, law, filter, limits, topics, frames)");
  // a section the program does not read is refused, not ignored
  EXPECT_EQ(refusal(complete(true), {false}),
            "parallax::calib: FILE: rig: this program takes no rig section (it has its own rig)");
  EXPECT_EQ(refusal(complete(false) + "goal:\n  desired_px: []\n", {false}),
            "parallax::calib: FILE: goal: this program takes no goal section (it has its own "
            "goal)");
}

TEST(ServoParams, AGoalIsThreeToEightPointsOfFourPixels) {
  ServoParamSections with_goal{false, true};
  const std::string goal =
      "goal:\n  desired_px:\n    - [1, 2, 3, 4]\n    - [5, 6, 7, 8]\n    - [9, 10, 11, 12.5]\n";
  const ServoParams p = load_servo_params(write("goal.yaml", complete(false) + goal), with_goal);
  ASSERT_EQ(p.desired_px.size(), 3u);
  EXPECT_EQ(p.desired_px[2][3], 12.5);
  EXPECT_EQ(refusal(complete(false), with_goal), "parallax::calib: FILE: goal: missing");
  EXPECT_EQ(refusal(complete(false) + "goal:\n  desired_px:\n    - [1, 2, 3, 4]\n", with_goal),
            "parallax::calib: FILE: goal.desired_px: must be a list of 3 to 8 points");
  EXPECT_EQ(refusal(complete(false) +
                        "goal:\n  desired_px:\n    - [1, 2, 3]\n    - [5, 6, 7, 8]\n    - [9, "
                        "10, 11, 12]\n",
                    with_goal),
            "parallax::calib: FILE: goal.desired_px[0]: must be [u_left, v_left, u_right, "
            "v_right]");
  EXPECT_EQ(refusal(complete(false) +
                        "goal:\n  desired_px:\n    - [1, 2, 3, .nan]\n    - [5, 6, 7, 8]\n    "
                        "- [9, 10, 11, 12]\n",
                    with_goal),
            "parallax::calib: FILE: goal.desired_px[0]: has a non-finite pixel");
}

TEST(ServoParams, ValuesOutOfRangeOrOfTheWrongKindAreRefused) {
  const auto bad = [](const std::string& from, const std::string& to) {
    return refusal(replaced(from, to, false), {false});
  };
  EXPECT_EQ(bad("rate_hz: 500", "rate_hz: 0"),
            "parallax::calib: FILE: control.rate_hz: must be in [1, 10000], got 0");
  EXPECT_EQ(bad("stale_timeout_s: 0.25", "stale_timeout_s: .nan"),
            "parallax::calib: FILE: control.stale_timeout_s: must be in (0, 10], got nan");
  EXPECT_EQ(bad("min_points: 3", "min_points: 3.5"),
            "parallax::calib: FILE: control.min_points: not a whole number: 3.5");
  EXPECT_EQ(bad("min_points: 3", "min_points: 9"),
            "parallax::calib: FILE: control.min_points: must be in [3, 8], got 9");
  EXPECT_EQ(bad("gain: 0.8", "gain: fast"),
            "parallax::calib: FILE: law.gain: not a number: 'fast'");
  EXPECT_EQ(bad("gain: 0.8", "gain: -0.8"),
            "parallax::calib: FILE: law.gain: must be in (0, 100], got -0.8");
  EXPECT_EQ(bad("kind: proportional_integral", "kind: pid"),
            "parallax::calib: FILE: law.kind: 'pid' is not proportional or proportional_integral");
  EXPECT_EQ(bad("kind: proportional_integral", "kind: proportional"),
            "parallax::calib: FILE: law.integral_gain: only with law.kind proportional_integral");
  // a filter's noise keys follow its kind: the EKF's angular key is unknown to the KF
  EXPECT_EQ(bad("kind: ekf_coordinated_turn", "kind: kf_constant_velocity"),
            "parallax::calib: FILE: filter.linear_acceleration_px: unknown key (filter has: "
            "kind, measurement_sigma_px, initial_variance_px2, max_missing_frames, "
            "acceleration_px)");
  EXPECT_EQ(bad("  max_missing_frames: 15\n", "  max_missing_frames: 1.5\n"),
            "parallax::calib: FILE: filter.max_missing_frames: not a whole number: 1.5");
  EXPECT_EQ(bad("  angular_acceleration: 2\n", ""),
            "parallax::calib: FILE: filter.angular_acceleration: missing");
  EXPECT_EQ(bad("kind: ekf_coordinated_turn", "kind: ukf"),
            "parallax::calib: FILE: filter.kind: 'ukf' is not none, kf_constant_velocity or "
            "ekf_coordinated_turn");
  // unlimited accelerations are said as .inf; an unlimited speed cannot be
  EXPECT_EQ(bad("max_linear_acceleration: 1.5", "max_linear_acceleration: .inf"), "accepted");
  EXPECT_EQ(bad("max_angular_speed: 1.0", "max_angular_speed: .inf"),
            "parallax::calib: FILE: limits.max_angular_speed: must be in (0, 100], got inf");
  EXPECT_EQ(bad("max_linear_acceleration: 1.5", "max_linear_acceleration: -.inf"),
            "parallax::calib: FILE: limits.max_linear_acceleration: must be in (0, inf], got "
            "-inf");
  EXPECT_EQ(bad("max_linear_speed: 0.25", "max_linear_speed: [1, 2]"),
            "parallax::calib: FILE: limits.max_linear_speed: not a number");
  EXPECT_EQ(bad("twist: /arm/servo/twist", "twist: arm/twist"),
            "parallax::calib: FILE: topics.twist: 'arm/twist' must start with '/' (a fully "
            "qualified name)");
  EXPECT_EQ(bad("parallax_servo_params: 1", "parallax_servo_params: 2"),
            "parallax::calib: FILE: parallax_servo_params: this is version 1 of the format, got "
            "'2'");
  EXPECT_EQ(
      bad("control:\n  rate_hz: 500\n  stale_timeout_s: 0.25\n  min_points: 3\n", "control: 500\n"),
      "parallax::calib: FILE: control: not a mapping of keys");
}

TEST(ServoParams, AnUnreadableRigIsNamedWithItsOwnReason) {
  const std::string r = refusal(replaced("../opencv_stereo.yml", "no_such_stereo.yml"));
  EXPECT_NE(r.find("parallax::calib: FILE: rig.calibration: the calibration cannot be read: "),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("no_such_stereo.yml: cannot open the file"), std::string::npos) << r;
  EXPECT_EQ(refusal("{}"), "parallax::calib: FILE: parallax_servo_params: missing");
  EXPECT_NE(refusal("- a\n- b\n").find("not a YAML mapping"), std::string::npos);
}

// The input a node reads: features, or each camera's images with the markers to find in
// them, the pairing tolerance and four more topics; each key required with images and
// refused without.
TEST(ServoParams, AnInputIsFeaturesOrImagesWithTheirMarkersAndTopics) {
  ServoParamSections with_input{false, false, true};
  const std::string image_topics =
      "  joint_states: /joint_states\n  left_image: /cam/left/image_raw\n"
      "  right_image: /right/image_raw\n  left_camera_info: /left/camera_info\n"
      "  right_camera_info: /right/camera_info\n";
  const auto images = [&](const std::string& input) {
    return replaced("  joint_states: /joint_states\n", image_topics, false) + input;
  };
  const ServoParams f = load_servo_params(
      write("features.yaml", complete(false) + "input:\n  kind: features\n"), with_input);
  EXPECT_EQ(f.input, ServoParams::Input::features);
  EXPECT_TRUE(f.markers.empty());
  EXPECT_TRUE(f.topics.left_image.empty());
  const ServoParams i = load_servo_params(
      write("images.yaml", images("input:\n  kind: images\n  target: markers\n  markers: default\n "
                                  " pairing_tolerance_s: 0.01\n")),
      with_input);
  EXPECT_EQ(i.input, ServoParams::Input::images);
  EXPECT_EQ(i.markers.size(), parallax::vision::default_markers().size());
  EXPECT_EQ(i.markers[0].r, parallax::vision::default_markers()[0].r);
  EXPECT_EQ(i.pairing_tolerance_s, 0.01);
  EXPECT_EQ(i.topics.left_image, "/cam/left/image_raw");
  EXPECT_EQ(i.topics.right_camera_info, "/right/camera_info");
  // a marker file, relative to the parameter file
  write("two_markers.txt", "red 255 0 0\ngreen 0 255 0 40 10 0.5 0.2\n");
  const ServoParams m = load_servo_params(
      write("marker_file.yaml",
            images("input:\n  kind: images\n  target: markers\n  markers: two_markers.txt\n"
                   "  pairing_tolerance_s: 0.01\n")),
      with_input);
  ASSERT_EQ(m.markers.size(), 2u);
  EXPECT_EQ(m.markers[1].g, 255);
  // refusals
  EXPECT_EQ(refusal(complete(false), with_input), "parallax::calib: FILE: input: missing");
  EXPECT_EQ(refusal(complete(false) + "input:\n  kind: video\n", with_input),
            "parallax::calib: FILE: input.kind: 'video' is not features or images");
  EXPECT_EQ(refusal(complete(false) + "input:\n  kind: features\n  markers: default\n", with_input),
            "parallax::calib: FILE: input.markers: unknown key (input has: kind)");
  EXPECT_EQ(refusal(images("input:\n  kind: features\n"), with_input),
            "parallax::calib: FILE: topics.left_image: only with input.kind images");
  EXPECT_EQ(refusal(complete(false) + "input:\n  kind: images\n  target: markers\n  markers: "
                                      "default\n  pairing_tolerance_s: "
                                      "0.01\n",
                    with_input),
            "parallax::calib: FILE: topics.left_image: missing");
  EXPECT_EQ(refusal(images("input:\n  kind: images\n  target: markers\n  markers: default\n"),
                    with_input),
            "parallax::calib: FILE: input.pairing_tolerance_s: missing");
  EXPECT_EQ(refusal(images("input:\n  kind: images\n  target: markers\n  markers: default\n  "
                           "pairing_tolerance_s: 0\n"),
                    with_input),
            "parallax::calib: FILE: input.pairing_tolerance_s: must be in (0, 1], got 0");
  const std::string r = refusal(images("input:\n  kind: images\n  target: markers\n  markers: "
                                       "none.txt\n  pairing_tolerance_s: 0.01\n"),
                                with_input);
  EXPECT_NE(r.find("parallax::calib: FILE: input.markers: the markers cannot be read: "),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("none.txt"), std::string::npos) << r;
  // AprilTags: the centres of 3 to 8 tags, or one tag's corners
  const std::string tags =
      "input:\n  kind: images\n  target: apriltag\n  family: tag36h11\n"
      "  pairing_tolerance_s: 0.01\n";
  const ServoParams c =
      load_servo_params(write("centres.yaml", images(tags + "  tags: [4, 1, 2, 3]\n")), with_input);
  EXPECT_EQ(c.target, ServoParams::Target::apriltag);
  EXPECT_EQ(c.tag_family, "tag36h11");
  EXPECT_EQ(c.tag_ids, (std::vector<int>{4, 1, 2, 3}));
  EXPECT_EQ(c.tag_corners_of, -1);
  EXPECT_TRUE(c.markers.empty());
  const ServoParams one =
      load_servo_params(write("corners.yaml", images(tags + "  tags: 7\n")), with_input);
  EXPECT_EQ(one.tag_corners_of, 7);
  EXPECT_TRUE(one.tag_ids.empty());
  EXPECT_EQ(refusal(images(tags + "  tags: [1, 2]\n"), with_input),
            "parallax::calib: FILE: input.tags: must be one tag id (its four corners) or a list "
            "of 3 to 8 tag ids (their centres)");
  EXPECT_EQ(refusal(images(tags + "  tags: [1, 2, 1]\n"), with_input),
            "parallax::calib: FILE: input.tags: tag 1 is named twice");
  EXPECT_EQ(refusal(images(tags + "  tags: 1.5\n"), with_input),
            "parallax::calib: FILE: input.tags: a tag id must be a whole number in [0, 65535]");
  EXPECT_EQ(refusal(images(tags + "  tags: 1\n  markers: default\n"), with_input),
            "parallax::calib: FILE: input.markers: unknown key (input has: kind, target, "
            "pairing_tolerance_s, family, tags)");
  EXPECT_EQ(refusal(images(replaced_in(tags, "tag36h11", "tag99") + "  tags: 1\n"), with_input),
            "parallax::calib: FILE: input.family: 'tag99' is not tag36h11, tag25h9, tag16h5 or "
            "tagStandard41h12");
  EXPECT_EQ(refusal(images("input:\n  kind: images\n  pairing_tolerance_s: 0.01\n"), with_input),
            "parallax::calib: FILE: input.target: missing");
  // a program that reads no input refuses the section
  EXPECT_EQ(refusal(complete(false) + "input:\n  kind: features\n", {false}),
            "parallax::calib: FILE: input: this program takes no input section (it reads "
            "features only)");
}

// The output a node sends: the twist alone, or also the joints' velocities of a named robot
// at its joint state, with the hand-eye pose, the damping, the timeout and one more topic.
TEST(ServoParams, AnOutputIsTheTwistOrJointVelocitiesOfANamedRobot) {
  ServoParamSections with_output{false, false, false, true};
  const std::string joints =
      "output:\n  kind: joint_velocities\n  robot: denso_vp6242\n"
      "  joint_names: [j1, j2, j3, j4, j5, j6]\n"
      "  flange_T_sensor: [0.01, -0.02, 0.1, 0, 0, 0.7071067811865476, 0.7071067811865476]\n"
      "  damping: 0.02\n  joint_state_timeout_s: 0.1\n";
  const auto with_topic = [](const std::string& output) {
    return replaced("  joint_states: /joint_states\n",
                    "  joint_states: /joint_states\n  joint_commands: /arm/commands\n", false) +
           output;
  };
  const ServoParams t = load_servo_params(
      write("twist.yaml", complete(false) + "output:\n  kind: twist\n"), with_output);
  EXPECT_EQ(t.output, ServoParams::Output::twist);
  EXPECT_TRUE(t.joint_names.empty());
  const ServoParams j = load_servo_params(write("joints.yaml", with_topic(joints)), with_output);
  EXPECT_EQ(j.output, ServoParams::Output::joint_velocities);
  EXPECT_EQ(j.robot, "denso_vp6242");
  ASSERT_EQ(j.joint_names.size(), 6u);
  EXPECT_EQ(j.joint_names[5], "j6");
  EXPECT_EQ(j.topics.joint_commands, "/arm/commands");
  EXPECT_EQ(j.damping, 0.02);
  EXPECT_EQ(j.joint_state_timeout_s, 0.1);
  // [x y z qx qy qz qw]: 90° about z, then the translation
  EXPECT_NEAR(j.flange_T_sensor.linear()(0, 1), -1.0, 1e-12);
  EXPECT_NEAR(j.flange_T_sensor.linear()(1, 0), 1.0, 1e-12);
  EXPECT_EQ(j.flange_T_sensor.translation().y(), -0.02);
  // a URDF, relative to the file, with its chain's links
  const ServoParams u = load_servo_params(
      write("urdf.yaml", with_topic(replaced_in(joints, "robot: denso_vp6242",
                                                "robot: arm.urdf\n  base_link: base\n  "
                                                "tip_link: tool0"))),
      with_output);
  EXPECT_EQ(u.robot, kDir + "/scratch_params/arm.urdf");
  EXPECT_EQ(u.tip_link, "tool0");
  // refusals
  EXPECT_EQ(refusal(complete(false), with_output), "parallax::calib: FILE: output: missing");
  EXPECT_EQ(refusal(complete(false) + "output:\n  kind: velocity\n", with_output),
            "parallax::calib: FILE: output.kind: 'velocity' is not twist or joint_velocities");
  EXPECT_EQ(refusal(joints + complete(false), with_output),
            "parallax::calib: FILE: topics.joint_commands: missing");
  EXPECT_EQ(refusal(with_topic("output:\n  kind: twist\n"), with_output),
            "parallax::calib: FILE: topics.joint_commands: only with output.kind "
            "joint_velocities");
  EXPECT_EQ(refusal(with_topic(replaced_in(joints, "robot: denso_vp6242", "robot: arm.urdf")),
                    with_output),
            "parallax::calib: FILE: output.base_link: missing");
  EXPECT_EQ(refusal(with_topic(replaced_in(joints, "robot: denso_vp6242",
                                           "robot: denso_vp6242\n  base_link: b")),
                    with_output),
            "parallax::calib: FILE: output.base_link: unknown key (output has: kind, robot, "
            "joint_names, flange_T_sensor, damping, joint_state_timeout_s)");
  EXPECT_EQ(refusal(with_topic(replaced_in(joints, "j1, j2", "j2, j2")), with_output),
            "parallax::calib: FILE: output.joint_names: 'j2' is named twice");
  EXPECT_EQ(
      refusal(with_topic(replaced_in(joints, "0.7071067811865476, 0.7071067811865476", "0.7, 0.7")),
              with_output),
      "parallax::calib: FILE: output.flange_T_sensor: the quaternion's norm is "
      "0.9899494936611665, not 1 (within 1e-6)");
  EXPECT_EQ(
      refusal(with_topic(replaced_in(joints, "[0.01, -0.02, 0.1, ", "[0.01, 0.1, ")), with_output),
      "parallax::calib: FILE: output.flange_T_sensor: must be [x, y, z, qx, qy, qz, qw]");
  EXPECT_EQ(refusal(with_topic(replaced_in(joints, "damping: 0.02", "damping: 0")), with_output),
            "parallax::calib: FILE: output.damping: must be in (0, 1], got 0");
  EXPECT_EQ(
      refusal(with_topic(replaced_in(joints, "  joint_state_timeout_s: 0.1\n", "")), with_output),
      "parallax::calib: FILE: output.joint_state_timeout_s: missing");
  EXPECT_EQ(refusal(complete(false) + "output:\n  kind: twist\n", {false}),
            "parallax::calib: FILE: output: this program takes no output section (it drives "
            "its own robot)");
}

}  // namespace
