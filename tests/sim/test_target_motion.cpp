#include <gtest/gtest.h>

#include <sstream>

#include "parallax/sim/scenario_space.hpp"
#include "parallax/sim/target_motion.hpp"
#include "parallax/sim/trajectory_file.hpp"

namespace {

using parallax::sim::FamilyParams;
using parallax::sim::PathFamily;
using parallax::sim::TargetMotion;
using V3 = Eigen::Vector3d;

// Speed measured by finite differences of the position, independent of the reported velocity.
double fd_speed(const TargetMotion& m, double t) {
  const double h = 1e-3;
  return (m.state(t + h).position - m.state(t - h).position).norm() / (2 * h);
}

TEST(TargetMotion, SinusoidTravelsAtTheThesisSpeedAlongTheCurve) {
  const TargetMotion m = TargetMotion::sinusoid(V3(0.3, 0, 0.1), 0.02);  // 2 cm/s (§4.2.2)
  for (double t = 1; t < 60; t += 3.7) {
    EXPECT_NEAR(fd_speed(m, t), 0.02, 2e-5) << t;  // 0.1 % (the 1 ms sampling)
    EXPECT_NEAR(m.state(t).velocity.norm(), 0.02, 2e-5) << t;
  }
  // It oscillates sideways by the amplitude and stays in its plane.
  double ymax = 0;
  for (double t = 0; t < 60; t += 0.01) ymax = std::max(ymax, m.state(t).position.y());
  EXPECT_NEAR(ymax, 0.04, 1e-4);
  EXPECT_NEAR(m.state(30).position.z(), 0.1, 1e-12);
}

TEST(TargetMotion, CircleConstantVelocityAndFixed) {
  const TargetMotion c = TargetMotion::circle(V3(0, 0, 0), 0.1, 0.05);
  EXPECT_LT(c.state(0).position.norm(), 1e-12);  // starts where it is told
  EXPECT_NEAR(fd_speed(c, 3.3), 0.05, 1e-6);
  EXPECT_NEAR((c.state(2 * M_PI * 0.1 / 0.05).position).norm(), 0.0, 1e-9);  // one lap
  EXPECT_NEAR(
      (c.state(1.0).velocity - (c.state(1.0 + 1e-6).position - c.state(1.0 - 1e-6).position) / 2e-6)
          .norm(),
      0, 1e-6);
  const TargetMotion v = TargetMotion::constant_velocity(V3(1, 2, 3), V3(0.01, 0, -0.02));
  EXPECT_TRUE(v.state(10).position.isApprox(V3(1.1, 2, 2.8)));
  const TargetMotion f = TargetMotion::fixed(V3(0.4, 0.1, 0));
  EXPECT_EQ(f.state(100).position, V3(0.4, 0.1, 0));
  EXPECT_TRUE(f.state(100).velocity.isZero());
  EXPECT_EQ(f.state(std::nan("")).position, V3(0.4, 0.1, 0));  // bad time: the start
}

TEST(TargetMotion, RandomSmoothIsSeededSmoothAndPlanar) {
  const TargetMotion a = TargetMotion::random_smooth(V3(0, 0, 0), 0.03, 5);
  const TargetMotion b = TargetMotion::random_smooth(V3(0, 0, 0), 0.03, 5);
  const TargetMotion c = TargetMotion::random_smooth(V3(0, 0, 0), 0.03, 6);
  EXPECT_EQ(a.state(17.3).position, b.state(17.3).position);
  EXPECT_NE(a.state(17.3).position, c.state(17.3).position);
  double vmax = 0, amax = 0;
  for (double t = 0.01; t < 60; t += 0.01) {
    vmax = std::max(vmax, a.state(t).velocity.norm());
    amax = std::max(amax, (a.state(t + 0.01).velocity - a.state(t).velocity).norm() / 0.01);
    EXPECT_EQ(a.state(t).position.z(), 0.0);
  }
  EXPECT_LT(vmax, 0.1);  // a few times the typical speed at most
  EXPECT_LT(amax, 0.2);  // smooth: bounded acceleration [m/s²]
}

TEST(TargetMotion, BadParametersThrow) {
  EXPECT_THROW(TargetMotion::circle(V3::Zero(), 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(TargetMotion::sinusoid(V3::Zero(), -1.0), std::invalid_argument);
  EXPECT_THROW(TargetMotion::constant_velocity(V3::Zero(), V3(std::nan(""), 0, 0)),
               std::invalid_argument);
}

// Every bounded family: seeded, inside its square, in its plane, and moving at its path
// speed (finite differences of the position) whenever it moves.
TEST(TargetMotion, FamiliesStayInTheirSquareAtTheirSpeed) {
  for (PathFamily f : {PathFamily::sinusoid, PathFamily::circle, PathFamily::line,
                       PathFamily::singer, PathFamily::stop_and_go, PathFamily::abrupt_turns}) {
    FamilyParams p;
    p.speed = 0.12;
    p.half_width = 0.08;
    p.radius = 0.04;
    p.duration = 20;
    p.seed = 3;
    const V3 start(0.3, -0.1, 0.2);
    const TargetMotion a = TargetMotion::family(f, start, p);
    const TargetMotion b = TargetMotion::family(f, start, p);
    EXPECT_EQ(a.state(11.1).position, b.state(11.1).position) << to_string(f);
    double moving = 0, stopped = 0;
    for (double t = 0.01; t < 19.9; t += 0.01) {
      const V3 d = a.state(t).position - start;
      EXPECT_LE(std::abs(d.x()), 0.08 + 1e-9) << to_string(f) << " t " << t;
      EXPECT_LE(std::abs(d.y()), 0.08 + 1e-9) << to_string(f) << " t " << t;
      EXPECT_NEAR(d.z(), 0.0, 1e-12) << to_string(f);
      const double v = fd_speed(a, t);
      if (v > 1e-3) {
        moving += 0.01;
        // At the path speed, but for the 1 ms steps around a reflection or a turn, and the
        // ramps of stop-and-go.
        if (f != PathFamily::stop_and_go && f != PathFamily::sinusoid) {
          EXPECT_LE(v, 0.12 * 1.001) << to_string(f) << " t " << t;
        }
      } else {
        stopped += 0.01;
      }
    }
    if (f == PathFamily::stop_and_go) {
      EXPECT_GT(stopped, 2.0);  // it stops (0.5–2 s each time)
      EXPECT_GT(moving, 8.0);
    } else {
      EXPECT_LT(stopped, 0.05) << to_string(f);
    }
  }
  // Abrupt turns turn abruptly: the heading changes by ≥ 60° within 2 ms somewhere.
  FamilyParams p;
  p.speed = 0.05;
  p.half_width = 1.0;  // no reflection
  p.seed = 9;
  const TargetMotion m = TargetMotion::family(PathFamily::abrupt_turns, V3::Zero(), p);
  int turns = 0;
  for (double t = 0.01; t < 20; t += 0.002) {
    const V3 v0 = m.state(t).velocity, v1 = m.state(t + 0.002).velocity;
    const double c = v0.dot(v1) / (v0.norm() * v1.norm());
    if (c < std::cos(59 * M_PI / 180)) ++turns;
  }
  EXPECT_GE(turns, 5);  // legs of 1–3 s over 20 s
  EXPECT_THROW(TargetMotion::family(PathFamily::line, V3::Zero(),
                                    [] {
                                      FamilyParams q;
                                      q.speed = -1;
                                      return q;
                                    }()),
               std::invalid_argument);
}

TEST(ScenarioSpace, DrawIsSeededAndInsideItsRanges) {
  parallax::sim::ScenarioSpace space;
  for (unsigned seed = 1; seed < 200; ++seed) {
    const auto d = parallax::sim::draw(space, seed);
    EXPECT_EQ(d.speed_mps, parallax::sim::draw(space, seed).speed_mps);
    EXPECT_GE(d.speed_mps, space.speed_min);
    EXPECT_LE(d.speed_mps, space.speed_max);
    EXPECT_LE(std::abs(d.start_roll_deg), space.start_roll_max_deg);
    EXPECT_GE(d.start_distance_m, space.start_distance_min);
    EXPECT_LE(d.start_distance_m, space.start_distance_max);
    EXPECT_EQ(d.frame_rate_hz, 30);
    EXPECT_EQ(d.latency_frames, 1);
    if (d.occluded_marker >= 0) {
      EXPECT_LT(d.occluded_marker, 4);
      EXPECT_GT(d.occlusion_to_s, d.occlusion_from_s);
    }
  }
  space.speed_max = -1;
  EXPECT_THROW(parallax::sim::draw(space, 1), std::invalid_argument);
}

TEST(Trajectory, ReadsInterpolatesAndHoldsTheLastPose) {
  std::istringstream in(
      "t,x,y,z,qx,qy,qz,qw\r\n"
      "0,0.4,0,0.2,0,0,0,1\r\n"
      "1,0.5,0.1,0.2,0,0,0.7071067811865476,0.7071067811865476\r\n"
      "\n");
  const TargetMotion m = parallax::sim::read_trajectory(in, "t.csv");
  EXPECT_TRUE(m.absolute());
  EXPECT_TRUE(m.state(0.5).position.isApprox(V3(0.45, 0.05, 0.2)));
  EXPECT_TRUE(m.state(0.5).velocity.isApprox(V3(0.1, 0.1, 0)));
  // Halfway between identity and 90° about z: 45° about z.
  EXPECT_NEAR(Eigen::AngleAxisd(m.state(0.5).orientation).angle(), M_PI / 4, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(m.state(0.5).orientation).axis().z(), 1.0, 1e-9);
  EXPECT_TRUE(m.state(5).position.isApprox(V3(0.5, 0.1, 0.2)));
  EXPECT_TRUE(m.state(5).velocity.isZero());
}

TEST(Trajectory, BadFilesAreRefusedWithLineAndReason) {
  const struct {
    const char* text;
    const char* says;
  } cases[] = {
      {"", "t.csv: empty"},
      {"t,x,y,z\n0,0,0,0\n", "t.csv:1: the header must be"},
      {"t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n", "needs at least two poses"},
      {"t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n1,0,0,0,0,0,1\n", "t.csv:3: expected 8 values"},
      {"t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n1,a,0,0,0,0,0,1\n",
       "t.csv:3: column x is not a number"},
      {"t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n1,nan,0,0,0,0,0,1\n",
       "t.csv:3: column x is not finite"},
      {"t,x,y,z,qx,qy,qz,qw\n0.5,0,0,0,0,0,0,1\n1,0,0,0,0,0,0,1\n",
       "t.csv:2: the first pose must be at t = 0"},
      {"t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n0,0,0,0,0,0,0,1\n",
       "t.csv:3: t = 0 does not increase"},
      {"t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n1,0,0,0,0,0,0,2\n",
       "t.csv:3: the quaternion is not a unit one"},
      {"t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n1,1000,0,0,0,0,0,1\n",
       "t.csv:3: a position is more than 100 m"},
  };
  for (const auto& c : cases) {
    std::istringstream in(c.text);
    try {
      (void)parallax::sim::read_trajectory(in, "t.csv");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos)
          << e.what() << " (wanted " << c.says << ")";
    }
  }
  EXPECT_THROW(parallax::sim::load_trajectory("/nonexistent/t.csv"), std::invalid_argument);
}

}  // namespace
