// No heap allocation on the control path: every hot call runs with Eigen's runtime malloc
// check armed (EIGEN_RUNTIME_NO_MALLOC, assertions on) and under a global operator new counter.
#define EIGEN_RUNTIME_NO_MALLOC
#ifdef NDEBUG
#undef NDEBUG
#endif

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "parallax/io/bcap.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/io/raw_doubles.hpp"
#include "parallax/io/udp_socket.hpp"
#include "parallax/parallax.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC 12 reports these replacement pairs as mismatched when it inlines them into a caller
// that allocates (a false positive: both sides are malloc/free here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

/// Runs `f` with allocation forbidden; returns how many operator-new calls it made.
template <class F>
long allocations_in(F&& f) {
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  return g_allocations.load() - before;
}

TEST(AllocationCounter, CountsAnAllocation) {
  // The counter itself works: a std::vector allocates through operator new.
  const long n = allocations_in([] {
    std::vector<int> v(100);
    v[3] = 1;
  });
  EXPECT_GE(n, 1);
}

template <class S>
class NoAllocation : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NoAllocation, Scalars);

TYPED_TEST(NoAllocation, PixelsToFeatures) {
  using S = TypeParam;
  using namespace parallax;
  const auto cam = PinholeCamera<S>::thesis_simulation();
  PixelPoints<S, 4> l, r;
  l << S(100), S(200), S(300), S(400), S(110), S(120), S(130), S(140);
  r = l;
  r(0, 2) = std::numeric_limits<S>::quiet_NaN();  // a bad pixel takes the failure path too
  Eigen::Matrix<S, 8, 1> mono;
  Eigen::Matrix<S, 16, 1> stereo;
  std::array<bool, 4> mv{};
  std::array<bool, 8> sv{};
  const long n = allocations_in([&] {
    for (int k = 0; k < 1000; ++k) {
      (void)mono_features(cam, l, mono, mv);
      (void)stereo_features(cam, cam, l, r, stereo, sv);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(mono.allFinite() && stereo.allFinite());
}

TYPED_TEST(NoAllocation, GeometryInteractionTriangulationAndPinv) {
  using S = TypeParam;
  using namespace parallax;
  // Everything constructed before the check (construction may validate and throw).
  const StereoRig<S> rig = StereoRig<S>::verged(S(0.11), S(0.5));
  const PinholeCamera<S> cam = PinholeCamera<S>::logitech_c270();
  const pinv::Svd svd;
  const pinv::DampedLeastSquares dls(S(0.05), S(0.01));
  const pinv::NormalEquations ne;
  const pinv::Guarded guarded;  // the servo's default: both its fast path and its fallback run
  Points<S, 4> pts;
  pts << S(-0.05), S(0.05), S(0.05), S(-0.05), S(-0.05), S(-0.05), S(0.05), S(0.05), S(0.5),
      S(0.5), S(0.55), S(0.55);
  MonoFeatures<S, 4> mono;
  mono << S(0.1), S(0.1), S(-0.1), S(0.1), S(0.1), S(-0.1), S(-0.1), S(-0.1);
  Eigen::Matrix<S, 4, 1> depths = Eigen::Matrix<S, 4, 1>::Constant(S(1));
  Eigen::Matrix<S, 16, 6> l16;
  Eigen::Matrix<S, 6, 16> p16;
  Eigen::Matrix<S, 8, 6> l8;
  Eigen::Matrix<S, 6, 8> p8;
  S sink = S(0);

  const long n = allocations_in([&] {
    for (int rep = 0; rep < 3; ++rep) {
      sink += velocity_twist(rig.left_T_sensor)(0, 0);
      sink += twist_exp(Twist<S>(Twist<S>::Constant(S(0.1))), S(0.01)).translation().x();
      Vec4<S> s;
      (void)rig.project(Vec3<S>(pts.col(0)), s);
      Eigen::Matrix<S, 16, 1> s_all;
      (void)rig.project(pts, s_all);
      sink += s_all(0);
      sink += point_interaction(S(0.1), S(0.2), S(1))(0, 0);
      (void)point_interaction<S, 4>(mono, depths, l8);
      (void)stereo_point_interaction<S, 4>(rig, pts, l16);
      sink += stereo_point_interaction(rig, Vec3<S>(pts.col(1)))(0, 0);
      sink += parallel_stereo_interaction(S(0.2), S(0.1), S(0.05), S(0.08))(0, 0);
      const auto t = triangulate(rig, Vec2<S>(s.template head<2>()), Vec2<S>(s.template tail<2>()));
      sink += t.point.z();
      sink += triangulation_covariance(rig, cam, cam, Vec2<S>(s.template head<2>()),
                                       Vec2<S>(s.template tail<2>()), S(0.5))
                  .covariance(2, 2);
      sink += triangulate_disparity(Vec2<S>(S(0.2), S(0)), Vec2<S>(S(0.1), S(0)), S(0.08)).point.z();
      sink += triangulate_verged_closed_form(Vec2<S>(s.template head<2>()),
                                             Vec2<S>(s.template tail<2>()), S(0.11))
                  .result.point.z();
      sink += cam.project(Vec3<S>(S(0.01), S(0.02), S(0.5))).uv.x();
      sink += cam.to_normalized(Vec2<S>(S(100), S(100))).x();
      sink += static_cast<S>(svd.compute(l16, p16).rank);
      sink += static_cast<S>(dls.compute(l16, p16).rank);
      sink += static_cast<S>(ne.compute(l16, p16).rank);
      sink += static_cast<S>(svd.compute(l8, p8).rank);
      sink += static_cast<S>(dls.compute(l8, p8).rank);
      sink += static_cast<S>(ne.compute(l8, p8).rank);
      sink += static_cast<S>(guarded.compute(l16, p16).rank);
      sink += static_cast<S>(guarded.compute(l8, p8).rank);
      sink += static_cast<S>(guarded.compute(Eigen::Matrix<S, 8, 6>(Eigen::Matrix<S, 8, 6>::Zero()), p8).rank);
      // The failure paths too.
      l16(0, 0) = std::numeric_limits<S>::quiet_NaN();
      sink += static_cast<S>(svd.compute(l16, p16).rank);
      sink += static_cast<S>(guarded.compute(l16, p16).rank);
      (void)stereo_point_interaction<S, 4>(rig, pts, l16);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

TYPED_TEST(NoAllocation, PredictorsAndTheFeatureBank) {
  using S = TypeParam;
  using namespace parallax;
  using namespace parallax::predict;
  KalmanFilter<ConstantVelocity<S>> kf;
  KalmanFilter<ConstantAcceleration<S>> ca;
  RecursiveLeastSquares<ConstantVelocity<S>> rls;
  ExtendedKalmanFilter<CoordinatedTurn<S>> ekf;
  UnscentedKalmanFilter<CoordinatedTurn<S>> ukf;
  FeatureBank<ExtendedKalmanFilter<CoordinatedTurn<S>>, 8> bank;
  typename decltype(bank)::Mask mask;
  mask.fill(true);
  mask[3] = false;
  Eigen::Matrix<S, 2, 8> z = Eigen::Matrix<S, 2, 8>::Constant(S(100));
  S sink = S(0);
  const long n = allocations_in([&] {
    for (int k = 0; k < 50; ++k) {
      const Vec2<S> m(S(100) + S(k), S(50) - S(k));
      const Vec2<S> ego(S(1), S(-2));
      auto step = [&](auto& f) {
        (void)f.predict(S(0.033), ego);
        (void)f.update(m);
        sink += f.position_ahead(S(0.066), ego).x() + f.velocity().y() + f.covariance()(0, 0);
      };
      step(kf);
      step(ca);
      step(rls);
      step(ekf);
      step(ukf);
      (void)kf.update(Vec2<S>(std::numeric_limits<S>::quiet_NaN(), S(0)));  // rejection path
      z.row(0).array() += S(1);
      (void)bank.observe(S(k) * S(0.033), z, mask);
      sink += bank.positions_at(S(k) * S(0.033) + S(0.07)).sum();
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

TYPED_TEST(NoAllocation, ServoLimitsAndJointSpace) {
  using S = TypeParam;
  using namespace parallax;
  using Bank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<S>>>;
  using StereoServo = Servo<StereoPoints<S, 4>, depth::Triangulated, interaction::Mean, Bank,
                            control::PredictorFeedForward>;
  using MonoServo = Servo<MonoPoints<S, 4>, depth::Fixed, interaction::Current, predict::None,
                          control::ProportionalIntegral, pinv::Svd>;
  typename StereoServo::Config sc;
  sc.features.rig = StereoRig<S>::parallel(S(0.08));
  Points<S, 4> pts;
  pts << S(-0.05), S(0.05), S(0.05), S(-0.05), S(-0.05), S(-0.05), S(0.05), S(0.05), S(0.5),
      S(0.5), S(0.5), S(0.5);
  Eigen::Matrix<S, 16, 1> s16;
  (void)sc.features.rig.project(pts, s16);
  sc.desired = s16 * S(1.2);
  sc.min_points = 3;  // the partial-visibility path runs below (point 3 unseen from k = 50, lost from 66)
  StereoServo stereo(sc);
  typename MonoServo::Config mc;
  Eigen::Matrix<S, 8, 1> s8;
  for (int i = 0; i < 4; ++i) s8.template segment<2>(2 * i) = pts.col(i).template head<2>() / pts(2, i);
  mc.desired = s8 * S(1.1);
  MonoServo mono(mc);
  // The servos with every default policy (current L, no predictor, P law, pinv::Guarded).
  using DefaultMono = Servo<MonoPoints<S, 4>, depth::Fixed>;
  using DefaultStereo = Servo<StereoPoints<S, 4>, depth::Triangulated>;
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
  control::JointLimits<S, 6> lim{arm.lower(), arm.upper(), arm.max_velocity(),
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
    for (int k = 0; k < 100; ++k) {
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

// Encoding and decoding a packet allocates nothing (issue 5): every codec, valid and rejected.
TEST(NoAllocationIo, EncodeAndDecodeEveryCodec) {
  using namespace parallax::io;
  std::uint8_t buf[framed::kMaxPacketSize];
  const double q[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  double out[9];
  framed::JointCommand jc, jo;
  jc.count = 6;
  framed::StereoFeatures fs, fo;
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
      delivered += sent == IoStatus::ok && rx.receive(in, sizeof in, &got, 1000, &from) == IoStatus::ok &&
                   got == size;
    }
  });
  EXPECT_EQ(io_allocs, 0);
  EXPECT_EQ(delivered, 200);
}

}  // namespace
