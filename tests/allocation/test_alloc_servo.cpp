// No heap allocation: servos, limits, the joint-space law, and the codecs.
#include <gtest/gtest.h>

#include "allocation/counter.hpp"
#include "parallax/io/bcap.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/io/raw_doubles.hpp"
#include "parallax/io/udp_socket.hpp"
#include "parallax/parallax.hpp"

namespace {

using ptest_alloc::allocations_in;
template <class S>
class NoAllocationServo : public ptest_alloc::NoAllocation<S> {};
TYPED_TEST_SUITE(NoAllocationServo, ptest_alloc::Scalars);

TYPED_TEST(NoAllocationServo, ServoLimitsAndJointSpace) {
  using S = TypeParam;
  using namespace parallax;
  using Bank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<S>>>;
  using StereoServo = servo::Servo<servo::StereoPoints<S, 4>, depth::Triangulated,
                                   interaction::Mean, Bank, control::PredictorFeedForward>;
  using MonoServo = servo::Servo<servo::MonoPoints<S, 4>, depth::Fixed, interaction::Current,
                                 predict::None, control::ProportionalIntegral, pinv::Svd>;
  typename StereoServo::Config sc;
  sc.features.rig = StereoRig<S>::parallel(S(0.08));
  Points<S, 4> pts;
  pts << S(-0.05), S(0.05), S(0.05), S(-0.05), S(-0.05), S(-0.05), S(0.05), S(0.05), S(0.5), S(0.5),
      S(0.5), S(0.5);
  Eigen::Matrix<S, 16, 1> s16;
  (void)sc.features.rig.project(pts, s16);
  sc.desired = s16 * S(1.2);
  sc.min_points =
      3;  // the partial-visibility path runs below (point 3 unseen from k = 50, lost from 66)
  StereoServo stereo(sc);
  typename MonoServo::Config mc;
  Eigen::Matrix<S, 8, 1> s8;
  for (int i = 0; i < 4; ++i)
    s8.template segment<2>(2 * i) = pts.col(i).template head<2>() / pts(2, i);
  mc.desired = s8 * S(1.1);
  MonoServo mono(mc);
  // The servos with every default policy (current L, no predictor, P law, pinv::Guarded).
  using DefaultMono = servo::Servo<servo::MonoPoints<S, 4>, depth::Fixed>;
  using DefaultStereo = servo::Servo<servo::StereoPoints<S, 4>, depth::Triangulated>;
  typename DefaultMono::Config dmc;
  dmc.desired = mc.desired;
  DefaultMono default_mono(dmc);
  typename DefaultStereo::Config dsc;
  dsc.features.rig = sc.features.rig;
  dsc.desired = sc.desired;
  DefaultStereo default_stereo(dsc);
  static_assert(noexcept(default_mono.update(S(0), std::declval<Twist<S>&>())));
  static_assert(noexcept(default_stereo.update(S(0), std::declval<Twist<S>&>())));
  const auto arm = robot::denso_vp6242<S>();
  const Pose<S> f_T_s = robot::thesis_flange_T_sensor<S>();
  robot::JointLimits<S, 6> lim{arm.lower(), arm.upper(), arm.max_velocity(),
                               Eigen::Matrix<S, 6, 1>::Constant(S(4))};
  const pinv::DampedLeastSquares dls(1e-3, 1e-3);
  Eigen::Matrix<S, 6, 1> q;
  q << S(0.1), S(0.3), S(1.6), S(0.05), S(1.1), S(0.2);
  Eigen::Matrix<S, 6, 1> qd = Eigen::Matrix<S, 6, 1>::Zero(), out = qd;
  static_assert(noexcept(stereo.update(S(0), std::declval<Twist<S>&>())));
  static_assert(noexcept(stereo.observe(S(0), s16)));
  static_assert(noexcept(mono.update(S(0), std::declval<Twist<S>&>())));
  static_assert(noexcept(stereo.set_executed_twist(std::declval<Twist<S>&>())));
  std::array<bool, 8> partial;
  partial.fill(true);
  partial[6] = false;
  S sink = S(0);
  const long n = allocations_in([&] {
    for (int k = 0; k < 600; ++k) {
      const S t = S(k) * S(0.01);
      Twist<S> v;
      if (k >= 50) {
        (void)stereo.observe(t, s16, partial);
      } else {
        (void)stereo.observe(t, s16);
      }
      (void)stereo.update(t, v);
      (void)stereo.set_executed_twist(v * S(0.9));
      sink += v.sum();
      (void)mono.observe(t, s8);
      (void)mono.update(t, v);
      sink += v.sum();
      (void)default_mono.observe(t, s8);
      (void)default_mono.update(t, v);
      sink += v.sum();
      (void)default_stereo.observe(t, s16);
      (void)default_stereo.update(t, v);
      sink += v.sum();
      (void)robot::joint_space_law(stereo.state().interaction, stereo.state().error, arm, q, f_T_s,
                                   S(1), dls, qd);
      (void)robot::twist_to_joints(arm, q, f_T_s, v, dls, qd);
      (void)lim.limit(q, qd, out, S(0.01), out);
      sink += out.sum();
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(stereo.predictor().lost(6));
  EXPECT_EQ(stereo.state().status, Status::ok);  // still servoing on three points
  EXPECT_EQ(default_mono.state().status, Status::ok);
  EXPECT_EQ(default_stereo.state().status, Status::ok);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

// 600 cycles of a 4-point stereo servo on the measurement `m` (observe, update, the executed
// twist), the last image point lost from cycle 300 on; the allocations they made, and the sum
// of the twists in `sink`.
template <class ServoT, class S>
long partial_loop_allocations(ServoT& servo, const Eigen::Matrix<S, 16, 1>& m, S& sink) {
  using parallax::Twist;
  std::array<bool, 8> partial;
  partial.fill(true);
  partial[7] = false;
  static_assert(noexcept(servo.update(S(0), std::declval<Twist<S>&>())));
  return allocations_in([&] {
    for (int k = 0; k < 600; ++k) {
      const S t = S(k) * S(0.01);
      Twist<S> v;
      (void)servo.observe(
          t, m,
          k >= 300 ? partial : std::array<bool, 8>{true, true, true, true, true, true, true, true});
      (void)servo.update(t, v);
      (void)servo.set_executed_twist(v);
      sink += v.sum();
    }
  });
}

// The triangulated 3-D point feature with a predictor bank (ego-motion through its own
// measurement_rate) and the predictor feed-forward law (its feature_rate), lost points included.
TYPED_TEST(NoAllocationServo, StereoPoints3DServo) {
  using S = TypeParam;
  using namespace parallax;
  using Bank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<S>>>;
  using ServoT = servo::Servo<servo::StereoPoints3D<S, 4>, depth::Triangulated, interaction::Mean,
                              Bank, control::PredictorFeedForward>;
  typename ServoT::Config c;
  c.features.rig = StereoRig<S>::verged(S(0.1), S(0.2));
  Points<S, 4> pts;
  pts << S(-0.05), S(0.05), S(0.05), S(-0.05), S(-0.05), S(-0.05), S(0.05), S(0.05), S(0.5), S(0.5),
      S(0.5), S(0.5);
  for (int i = 0; i < 4; ++i) c.desired.template segment<3>(3 * i) = pts.col(i) * S(0.8);
  c.min_points = 3;
  c.integrate_ego_motion = true;  // its history ring wraps within the 600 cycles
  ServoT servo(c);
  Eigen::Matrix<S, 16, 1> m;
  (void)c.features.rig.project(pts, m);
  S sink = S(0);
  EXPECT_EQ(partial_loop_allocations(servo, m, sink), 0);
  EXPECT_TRUE(servo.predictor().lost(7));
  EXPECT_EQ(servo.state().status, Status::ok);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

// The stereo pose check, on every frame: triangulation and the quaternion fit on the stack.
TYPED_TEST(NoAllocationServo, StereoPoseOffset) {
  using S = TypeParam;
  using namespace parallax;
  const StereoRig<S> rig = StereoRig<S>::verged(S(0.08), S(0.17));
  Points<S, 4> pts;
  pts << S(-0.02), S(0.02), S(0.02), S(-0.02), S(-0.02), S(-0.02), S(0.02), S(0.02), S(0.3), S(0.3),
      S(0.31), S(0.3);
  Eigen::Matrix<S, 16, 1> goal, now;
  (void)rig.project(pts, goal);
  std::array<bool, 8> seen;
  seen.fill(true);
  S sink = S(0);
  const long n = allocations_in([&] {
    for (int k = 0; k < 1000; ++k) {
      now = goal;
      now(0) += S(1e-4) * S(k % 7);
      seen[3] = k % 2 == 0;  // a hidden point every other frame
      const servo::PoseOffset<S> o = servo::stereo_pose_offset<S, 4>(rig, now, goal, seen);
      sink += o.distance;
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

// The mono pose check: the Gauss–Newton fit on the stack, a hidden point's frames refused.
TYPED_TEST(NoAllocationServo, MonoPoseOffset) {
  using S = TypeParam;
  using namespace parallax;
  Eigen::Matrix<S, 8, 1> goal, now;
  goal << S(-0.07), S(-0.07), S(0.07), S(-0.07), S(0.07), S(0.07), S(-0.07), S(0.07);
  const Eigen::Matrix<S, 4, 1> z = Eigen::Matrix<S, 4, 1>::Constant(S(0.26));
  std::array<bool, 4> seen;
  seen.fill(true);
  S sink = S(0);
  const long n = allocations_in([&] {
    for (int k = 0; k < 1000; ++k) {
      now = goal * S(1 + 0.01 * (k % 5));
      now(0) += S(1e-3) * S(k % 7);
      seen[1] = k % 3 != 0;  // a hidden point (too few) every third frame
      const servo::PoseOffset<S> o = servo::mono_pose_offset<S, 4>(now, goal, z, seen);
      sink += o.distance;
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

// A stack of stereo image points and triangulated points (the rows differ by group), with a
// predictor bank and the predictor feed-forward law, lost points included.
TYPED_TEST(NoAllocationServo, FeatureStackServo) {
  using S = TypeParam;
  using namespace parallax;
  using Bank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<S>>>;
  using Stack = servo::FeatureStack<servo::StereoPoints<S, 2>, servo::StereoPoints3D<S, 2>>;
  using ServoT = servo::Servo<Stack, depth::Triangulated, interaction::Current, Bank,
                              control::PredictorFeedForward>;
  typename ServoT::Config c;
  const StereoRig<S> rig = StereoRig<S>::verged(S(0.1), S(0.2));
  c.features.template part<0>().rig = rig;
  c.features.template part<1>().rig = rig;
  Points<S, 4> pts;
  pts << S(-0.05), S(0.05), S(0.05), S(-0.05), S(-0.05), S(-0.05), S(0.05), S(0.05), S(0.5), S(0.5),
      S(0.5), S(0.5);
  Eigen::Matrix<S, 16, 1> m, m_goal;
  (void)rig.project(pts, m);
  (void)rig.project(Points<S, 4>(pts * S(0.8)), m_goal);
  typename ServoT::GroupMask all;
  all.fill(true);
  ASSERT_EQ(c.features.features(depth::Triangulated{}, m_goal, all, c.desired), Status::ok);
  c.min_points = 3;
  ServoT servo(c);
  S sink = S(0);
  EXPECT_EQ(partial_loop_allocations(servo, m, sink), 0);
  EXPECT_TRUE(servo.predictor().lost(7));
  EXPECT_EQ(servo.state().status, Status::ok);
  EXPECT_TRUE(servo.state().interaction.template bottomRows<3>().isZero(0));  // its rows out
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

// Encoding and decoding a packet allocates nothing: every codec, valid and rejected.
TEST(NoAllocationIo, EncodeAndDecodeEveryCodec) {
  using namespace parallax::io;
  std::uint8_t buf[framed::kMaxPacketSize];
  const double q[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  double out[9];
  framed::JointCommand jc, jo;
  jc.count = 6;
  framed::StereoPixels fs, fo;
  bcap::SlvMove sm;
  bcap::Reply rep;
  std::size_t n = 0;
  long ok = 0;
  const long allocs = allocations_in([&] {
    for (int k = 0; k < 1000; ++k) {
      ok += raw::encode(q, 6, buf, sizeof buf, &n) == WireStatus::ok;
      ok += raw::decode(buf, n, out, 6) == WireStatus::ok;
      ok += framed::encode(jc, buf, sizeof buf, &n) == WireStatus::ok;
      ok += framed::decode(buf, n, jo) == WireStatus::ok;
      ok += framed::decode(buf, n - 1, jo) == WireStatus::truncated;
      ok += framed::encode(fs, buf, sizeof buf, &n) == WireStatus::ok;
      ok += framed::decode(buf, n, fo) == WireStatus::ok;
      ok += bcap::encode_slv_move(bcap::next_serial(static_cast<std::uint16_t>(k)), 1, q, 8, buf,
                                  sizeof buf, &n) == WireStatus::ok;
      ok += bcap::decode_slv_move(buf, n, sm) == WireStatus::ok;
      ok += bcap::encode_reply(1, 0x900, q, 6, buf, sizeof buf, &n) == WireStatus::ok;
      ok += bcap::decode_reply(buf, n, rep) == WireStatus::ok;
    }
  });
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(ok, 11 * 1000);

  // Sending and receiving on loopback: sockets made before, buffers the caller's.
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  UdpSocket tx = UdpSocket::connect("127.0.0.1", rx.local_port());
  UdpSocket tx_any = UdpSocket::bind("127.0.0.1", 0);  // unconnected: sends with send_to
  const Endpoint to = Endpoint::resolve("127.0.0.1", rx.local_port());
  std::uint8_t in[framed::kMaxPacketSize];
  long delivered = 0;
  const long io_allocs = allocations_in([&] {
    for (int k = 0; k < 200; ++k) {
      std::size_t size = 0, got = 0;
      (void)framed::encode(jc, buf, sizeof buf, &size);
      const IoStatus sent = (k % 2) ? tx.send(buf, size, 100) : tx_any.send_to(to, buf, size, 100);
      Endpoint from;
      delivered += sent == IoStatus::ok &&
                   rx.receive(in, sizeof in, &got, 1000, &from) == IoStatus::ok && got == size;
    }
  });
  EXPECT_EQ(io_allocs, 0);
  EXPECT_EQ(delivered, 200);
}

}  // namespace
