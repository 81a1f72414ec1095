// Parallax side by side with ViSP's vpServo on one 4-point eye-in-hand IBVS step:
// the same current features, the same depth (Z known, equal for the four points), the current
// interaction matrix, λ = 0.5, an undamped pseudo-inverse (ViSP: PSEUDO_INVERSE by SVD;
// Parallax: its default `pinv::Guarded`, exact on this well-conditioned task, and `pinv::Svd`,
// ViSP's algorithm), and the stereo step beside its hand-written floor. Before
// timing, the program checks that every implementation gives the same twist to 1e-9 (the
// stereo floor against the stereo servo) and exits 1 if not. Every benchmark also reports
// `allocs_per_step`: heap allocations (malloc, calloc, realloc, operator new — all of them end in
// malloc) per step, counted by interposing glibc's allocator in this program.
#include <visp3/core/vpColVector.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <cstdio>
#include <cstdlib>
#include <parallax/parallax.hpp>

#include "bench_common.hpp"

// ---- allocation counting: glibc's allocator under every malloc of the process ----
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}
namespace {
thread_local long g_allocations = 0;  // thread_local: no atomics on the timed path
}
extern "C" {
void* malloc(std::size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  ++g_allocations;
  return __libc_realloc(p, n);
}
void* memalign(std::size_t align, std::size_t n) {
  ++g_allocations;
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  ++g_allocations;
  *out = __libc_memalign(align, n);
  return *out ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t align, std::size_t n) {
  ++g_allocations;
  return __libc_memalign(align, n);
}
void free(void* p) { __libc_free(p); }
}

namespace {

using namespace parallax;
constexpr double kLambda = 0.5;
constexpr double kDepth = 0.5;  // [m], every point (depth::Fixed holds one depth)

/// The thesis's §4.2.1 initial and desired pixels (f = 800 px, principal point (512, 512)),
/// normalized: a well-conditioned 4-point task (σ_min ≈ 0.047 of the 8 × 6 L at Z = 0.5 m).
struct Task {
  Eigen::Matrix<double, 8, 1> s, s_star;
  Task() {
    const double u[4] = {382, 641, 382, 641}, v[4] = {382, 382, 642, 642};
    const double ud[4] = {517, 848, 578, 941}, vd[4] = {532, 463, 867, 818};
    for (int i = 0; i < 4; ++i) {
      s(2 * i) = (u[i] - 512) / 800;
      s(2 * i + 1) = (v[i] - 512) / 800;
      s_star(2 * i) = (ud[i] - 512) / 800;
      s_star(2 * i + 1) = (vd[i] - 512) / 800;
    }
  }
};

// ---- ViSP: vpFeaturePoint::buildFrom for the 4 points + vpServo::computeControlLaw ----
struct VispStep {
  vpServo task;
  vpFeaturePoint p[4], pd[4];
  explicit VispStep(const Task& t) {
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
    task.setLambda(kLambda);
    for (int i = 0; i < 4; ++i) {
      pd[i].buildFrom(t.s_star(2 * i), t.s_star(2 * i + 1), kDepth);
      p[i].buildFrom(t.s(2 * i), t.s(2 * i + 1), kDepth);
      task.addFeature(p[i], pd[i]);
    }
  }
  Eigen::Matrix<double, 6, 1> step(const Eigen::Matrix<double, 8, 1>& s) {
    for (int i = 0; i < 4; ++i) p[i].buildFrom(s(2 * i), s(2 * i + 1), kDepth);
    const vpColVector v = task.computeControlLaw();
    Eigen::Matrix<double, 6, 1> out;
    for (int k = 0; k < 6; ++k) out(k) = v[static_cast<unsigned>(k)];
    return out;
  }
};

// ---- Parallax: the composed servo with its default policies ----
using MonoServo =
    servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed>;  // Current, None, P, Guarded
template <class ServoT = MonoServo>
ServoT make_mono(const Task& t) {
  typename ServoT::Config c;
  c.depth.z = kDepth;
  c.law.gain = control::Gain::constant(kLambda);
  c.desired = t.s_star;
  return ServoT(c);
}

// ---- the floor: the same step by hand, fixed-size Eigen, no library code ----
/// L⁺ = (LᵀL)⁻¹Lᵀ formed explicitly, as ViSP and Parallax do (the servo exposes L⁺).
template <int R>
Eigen::Matrix<double, 6, R> explicit_pinv(const Eigen::Matrix<double, R, 6>& l) {
  Eigen::Matrix<double, 6, 6> g;
  g.noalias() = l.transpose().lazyProduct(l);
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(g);
  // (LᵀL)⁻¹ = C⁻ᵀC⁻¹ from the Cholesky factor C, inverted by forward substitution (the
  // arithmetic of the library's default policy, without its certificate and checks).
  const Eigen::Matrix<double, 6, 6> c = llt.matrixL();
  Eigen::Matrix<double, 6, 6> ci = Eigen::Matrix<double, 6, 6>::Zero();
  for (int j = 0; j < 6; ++j) {
    ci(j, j) = 1.0 / c(j, j);
    for (int i = j + 1; i < 6; ++i) {
      double acc = 0;
      for (int k = j; k < i; ++k) acc += c(i, k) * ci(k, j);
      ci(i, j) = -acc / c(i, i);
    }
  }
  Eigen::Matrix<double, 6, 6> gi;
  gi.noalias() = ci.transpose().lazyProduct(ci);
  Eigen::Matrix<double, 6, R> lp;
  lp.noalias() = gi.lazyProduct(l.transpose());
  return lp;
}

Eigen::Matrix<double, 8, 6> mono_interaction(const Eigen::Matrix<double, 8, 1>& s) {
  Eigen::Matrix<double, 8, 6> l;
  const double iz = 1.0 / kDepth;
  for (int i = 0; i < 4; ++i) {
    const double x = s(2 * i), y = s(2 * i + 1);
    l.row(2 * i) << -iz, 0, x * iz, x * y, -(1 + x * x), y;
    l.row(2 * i + 1) << 0, -iz, y * iz, 1 + y * y, -x * y, -x;
  }
  return l;
}

/// v = −λ L⁺ e with L⁺ formed explicitly, as ViSP does.
Eigen::Matrix<double, 6, 1> eigen_baseline(const Eigen::Matrix<double, 8, 1>& s,
                                           const Eigen::Matrix<double, 8, 1>& s_star) {
  return -kLambda * (explicit_pinv<8>(mono_interaction(s)) * (s - s_star));
}

/// v = −λ (LᵀL)⁻¹ Lᵀ e by a Cholesky solve, no L⁺ formed: the floor of a servo that applies
/// L⁺ by a solve, as Parallax's default policies do.
Eigen::Matrix<double, 6, 1> eigen_baseline_solve(const Eigen::Matrix<double, 8, 1>& s,
                                                 const Eigen::Matrix<double, 8, 1>& s_star) {
  const Eigen::Matrix<double, 8, 6> l = mono_interaction(s);
  Eigen::Matrix<double, 6, 6> g;
  g.noalias() = l.transpose().lazyProduct(l);
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(g);
  return -kLambda * llt.solve(l.transpose() * (s - s_star));
}

/// Allocations per step over `n` calls of `f`.
template <class F>
double allocations_per_step(F&& f, int n = 1000) {
  const long before = g_allocations;
  for (int i = 0; i < n; ++i) f();
  return static_cast<double>(g_allocations - before) / n;
}

// The inputs alternate by ±1e-7 between calls so the compiler cannot hoist the work.
void BM_MonoStep_ViSP(benchmark::State& state) {
  const Task t;
  VispStep visp(t);
  Eigen::Matrix<double, 8, 1> s = t.s;
  double sign = 1;
  auto step = [&] {
    s(0) += sign * 1e-7;
    sign = -sign;
    const Eigen::Matrix<double, 6, 1> v = visp.step(s);
    benchmark::DoNotOptimize(v.data());
  };
  pbench::run_with_worst_case(state, step);
  state.counters["allocs_per_step"] = allocations_per_step(step);
}

/// Times observe + update of `servo` on features `s` (perturbed as above), and counts.
template <class ServoT, class Features>
void time_servo(benchmark::State& state, ServoT& servo, Features s) {
  double sign = 1, time = 0;
  auto step = [&] {
    s(0) += sign * 1e-7;
    sign = -sign;
    time += 1e-3;
    Twist<double> v;
    (void)servo.observe(time, s);
    const Status st = servo.update(time, v);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(v.data());
  };
  pbench::run_with_worst_case(state, step);
  state.counters["allocs_per_step"] = allocations_per_step(step);
}

void BM_MonoStep_Parallax(benchmark::State& state) {
  const Task t;
  MonoServo servo = make_mono(t);
  time_servo(state, servo, t.s);
}

// The same servo with `pinv::Svd`: the algorithm ViSP uses (an SVD pseudo-inverse), so this
// ratio compares implementations, where the default's compares algorithms as well.
using MonoServoSvd = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed, interaction::Current,
                                  predict::None, control::Proportional, pinv::Svd>;

void BM_MonoStep_ParallaxSvd(benchmark::State& state) {
  const Task t;
  MonoServoSvd servo = make_mono<MonoServoSvd>(t);
  time_servo(state, servo, t.s);
}

template <bool kSolve>
void mono_floor(benchmark::State& state) {
  const Task t;
  Eigen::Matrix<double, 8, 1> s = t.s;
  double sign = 1;
  auto step = [&] {
    s(0) += sign * 1e-7;
    sign = -sign;
    const Eigen::Matrix<double, 6, 1> v =
        kSolve ? eigen_baseline_solve(s, t.s_star) : eigen_baseline(s, t.s_star);
    benchmark::DoNotOptimize(v.data());
  };
  pbench::run_with_worst_case(state, step);
  state.counters["allocs_per_step"] = allocations_per_step(step);
}
void BM_MonoStep_EigenBaseline(benchmark::State& state) { mono_floor<false>(state); }
void BM_MonoStep_EigenBaselineSolve(benchmark::State& state) { mono_floor<true>(state); }

// The full stereo 4-point step with the default policies: triangulation of the 4 points on
// the thesis's verged rig (b = 11 cm, θ = 30°), the 16 × 6 stacked L, Guarded, P law.
using StereoServo = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;
struct StereoTask {
  StereoServo::Config c;
  Eigen::Matrix<double, 16, 1> s;
  StereoTask() {
    c.features.rig = StereoRig<double>::verged(0.11, 30 * M_PI / 180);
    c.law.gain = control::Gain::constant(kLambda);
    Points<double, 4> target;  // a 5 cm square 0.12 m ahead, where both cameras see it
    target << -0.025, 0.025, -0.025, 0.025, -0.025, -0.025, 0.025, 0.025, 0.12, 0.12, 0.12, 0.12;
    (void)c.features.rig.project(target, s);
    Points<double, 4> goal = target;
    goal.row(2).array() = 0.1;
    Eigen::Matrix<double, 16, 1> sd;
    (void)c.features.rig.project(goal, sd);
    c.desired = sd;
  }
};

void BM_StereoStep_Parallax(benchmark::State& state) {
  const StereoTask t;
  StereoServo servo(t.c);
  time_servo(state, servo, t.s);
}

// ---- the stereo floor: the same step by hand in fixed-size Eigen, no library code ----
// Per point: the midpoint of the two rays' common perpendicular (P in {S}), each camera's
// eq 2.21 rows at P_c = c_T_S P times that camera's twist matrix [R, [t]×R; 0, R] (formed once,
// as any hand-written servo would), stacked 16 × 6; L⁺ by Cholesky of LᵀL; v = −λ L⁺ e.
struct StereoBaseline {
  Eigen::Matrix3d r[2];
  Eigen::Vector3d t[2], centre[2];
  Eigen::Matrix<double, 6, 6> twist[2];
  explicit StereoBaseline(const StereoRig<double>& rig) {
    const Eigen::Isometry3d* poses[2] = {&rig.left_T_sensor, &rig.right_T_sensor};
    for (int c = 0; c < 2; ++c) {
      r[c] = poses[c]->linear();
      t[c] = poses[c]->translation();
      centre[c] = -r[c].transpose() * t[c];
      Eigen::Matrix3d tx;
      tx << 0, -t[c].z(), t[c].y(), t[c].z(), 0, -t[c].x(), -t[c].y(), t[c].x(), 0;
      twist[c].setZero();
      twist[c].topLeftCorner<3, 3>() = r[c];
      twist[c].topRightCorner<3, 3>() = tx * r[c];
      twist[c].bottomRightCorner<3, 3>() = r[c];
    }
  }
  /// The hand-written floor: v = −λ (LᵀL)⁻¹ Lᵀ e by a Cholesky solve, no L⁺ formed.
  Eigen::Matrix<double, 6, 1> step(const Eigen::Matrix<double, 16, 1>& s,
                                   const Eigen::Matrix<double, 16, 1>& s_star) const {
    const Eigen::Matrix<double, 16, 6> l = stack(s);
    Eigen::Matrix<double, 6, 6> g;
    g.noalias() = l.transpose().lazyProduct(l);
    const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(g);
    return -kLambda * llt.solve(l.transpose() * (s - s_star));
  }
  /// The same with L⁺ formed explicitly as the mono floor does (what the servo's contract
  /// needs: `ServoState::pseudo_inverse`), to tell what the explicit L⁺ costs.
  Eigen::Matrix<double, 6, 1> step_explicit(const Eigen::Matrix<double, 16, 1>& s,
                                            const Eigen::Matrix<double, 16, 1>& s_star) const {
    return -kLambda * (explicit_pinv<16>(stack(s)) * (s - s_star));
  }
  /// The 16 × 6 stacked L at the triangulated points.
  Eigen::Matrix<double, 16, 6> stack(const Eigen::Matrix<double, 16, 1>& s) const {
    Eigen::Matrix<double, 16, 6> l;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d dl = r[0].transpose() * Eigen::Vector3d(s(4 * i), s(4 * i + 1), 1);
      const Eigen::Vector3d dr = r[1].transpose() * Eigen::Vector3d(s(4 * i + 2), s(4 * i + 3), 1);
      const Eigen::Vector3d w0 = centre[0] - centre[1];
      const double a = dl.dot(dl), b = dl.dot(dr), c = dr.dot(dr), d = dl.dot(w0), e = dr.dot(w0);
      const double den = a * c - b * b;
      const double sl = (b * e - c * d) / den, sr = (a * e - b * d) / den;
      const Eigen::Vector3d p = 0.5 * (centre[0] + sl * dl + centre[1] + sr * dr);
      for (int cam = 0; cam < 2; ++cam) {
        const Eigen::Vector3d pc = r[cam] * p + t[cam];
        const double iz = 1.0 / pc.z(), x = pc.x() * iz, y = pc.y() * iz;
        Eigen::Matrix<double, 2, 6> rows;
        rows << -iz, 0, x * iz, x * y, -(1 + x * x), y, 0, -iz, y * iz, 1 + y * y, -x * y, -x;
        l.middleRows<2>(4 * i + 2 * cam).noalias() = rows * twist[cam];
      }
    }
    return l;
  }
};

template <bool kExplicit>
void stereo_floor(benchmark::State& state) {
  const StereoTask t;
  const StereoBaseline base(t.c.features.rig);
  Eigen::Matrix<double, 16, 1> s = t.s;
  double sign = 1;
  auto step = [&] {
    s(0) += sign * 1e-7;
    sign = -sign;
    const Eigen::Matrix<double, 6, 1> v =
        kExplicit ? base.step_explicit(s, t.c.desired) : base.step(s, t.c.desired);
    benchmark::DoNotOptimize(v.data());
  };
  pbench::run_with_worst_case(state, step);
  state.counters["allocs_per_step"] = allocations_per_step(step);
}
void BM_StereoStep_EigenBaseline(benchmark::State& state) { stereo_floor<false>(state); }
void BM_StereoStep_EigenBaselineExplicitPinv(benchmark::State& state) { stereo_floor<true>(state); }

BENCHMARK(BM_MonoStep_ViSP);
BENCHMARK(BM_MonoStep_Parallax);
BENCHMARK(BM_MonoStep_ParallaxSvd);
BENCHMARK(BM_MonoStep_EigenBaseline);
BENCHMARK(BM_MonoStep_EigenBaselineSolve);
BENCHMARK(BM_StereoStep_Parallax);
BENCHMARK(BM_StereoStep_EigenBaseline);
BENCHMARK(BM_StereoStep_EigenBaselineExplicitPinv);

/// ViSP, Parallax and the baseline agree on the twist, or the figures mean nothing.
bool same_outputs() {
  const Task t;
  VispStep visp(t);
  MonoServo servo = make_mono(t);
  const Eigen::Matrix<double, 6, 1> v_visp = visp.step(t.s);
  Twist<double> v_par;
  (void)servo.observe(0.0, t.s);
  const Status st = servo.update(0.0, v_par);
  const Eigen::Matrix<double, 6, 1> v_base = eigen_baseline(t.s, t.s_star);
  const double d_par = (v_par - v_visp).cwiseAbs().maxCoeff();
  const double d_base =
      std::max((v_base - v_visp).cwiseAbs().maxCoeff(),
               (eigen_baseline_solve(t.s, t.s_star) - v_visp).cwiseAbs().maxCoeff());
  std::printf("bench_peer_visp: twist ViSP      [%s]\n", "vx vy vz wx wy wz");
  std::printf("  ViSP      %+.12f %+.12f %+.12f %+.12f %+.12f %+.12f\n", v_visp(0), v_visp(1),
              v_visp(2), v_visp(3), v_visp(4), v_visp(5));
  std::printf(
      "  Parallax  %+.12f %+.12f %+.12f %+.12f %+.12f %+.12f  (status %s, max |diff| %.2e)\n",
      v_par(0), v_par(1), v_par(2), v_par(3), v_par(4), v_par(5), to_string(st), d_par);
  std::printf("  baseline  %+.12f %+.12f %+.12f %+.12f %+.12f %+.12f  (max |diff| %.2e)\n",
              v_base(0), v_base(1), v_base(2), v_base(3), v_base(4), v_base(5), d_base);
  // 1e-9 absolute on twists of order 0.1–1: far above the ≈ 1e-14 rounding of either route,
  // far below any difference of method (a damping of 1e-3 would move them by ≈ 1e-3).
  MonoServoSvd svd = make_mono<MonoServoSvd>(t);
  Twist<double> v_svd;
  (void)svd.observe(0.0, t.s);
  const Status st_svd = svd.update(0.0, v_svd);
  const double d_svd = (v_svd - v_visp).cwiseAbs().maxCoeff();
  std::printf("  Parallax Svd  max |diff| %.2e (status %s)\n", d_svd, to_string(st_svd));
  // The stereo floor against the stereo servo.
  const StereoTask stask;
  StereoServo stereo(stask.c);
  Twist<double> v_st;
  (void)stereo.observe(0.0, stask.s);
  const Status st_st = stereo.update(0.0, v_st);
  const StereoBaseline sbase(stask.c.features.rig);
  const Eigen::Matrix<double, 6, 1> v_sb = sbase.step(stask.s, stask.c.desired);
  const Eigen::Matrix<double, 6, 1> v_se = sbase.step_explicit(stask.s, stask.c.desired);
  const double d_st =
      std::max((v_st - v_sb).cwiseAbs().maxCoeff(), (v_st - v_se).cwiseAbs().maxCoeff());
  std::printf("  stereo: Parallax vs both hand-written floors max |diff| %.2e (status %s)\n", d_st,
              to_string(st_st));
  const bool ok = st == Status::ok && v_visp.allFinite() && d_par <= 1e-9 && d_base <= 1e-9 &&
                  servo.state().pinv.damping == 0.0 && st_svd == Status::ok && d_svd <= 1e-9 &&
                  st_st == Status::ok && stereo.state().pinv.damping == 0.0 && d_st <= 1e-9;
  if (!ok)
    std::fprintf(stderr, "bench_peer_visp: the twists differ by more than 1e-9; not timing\n");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (!same_outputs()) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
