#include <Eigen/QR>
#include <Eigen/SVD>  // an independent reference for the gain checks
#include <random>
#include <type_traits>

#include "parallax/core/pinv.hpp"
#include "parallax/interaction/point.hpp"
#include "test_util.hpp"

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

using parallax::Status;

/// A = U diag(σ) Vᵀ with random orthogonal U, V: a matrix of known singular values.
template <int R, int C>
Eigen::Matrix<double, R, C> with_singular_values(
    const Eigen::Matrix<double, (R < C ? R : C), 1>& s) {
  // A random orthogonal matrix as a product of Givens rotations with random angles (three
  // passes over every plane): as random as a QR of a Gaussian matrix for these tests, and
  // without instantiating HouseholderQR at each size (build cost).
  auto random_orthogonal = [](auto n_tag) {
    constexpr int n = decltype(n_tag)::value;
    Eigen::Matrix<double, n, n> m = Eigen::Matrix<double, n, n>::Identity();
    for (int pass = 0; pass < 3; ++pass)
      for (int p = 0; p < n; ++p)
        for (int q = p + 1; q < n; ++q) {
          const double phi = ptest::uniform(-3.14159265358979, 3.14159265358979);
          const double c = std::cos(phi), s = std::sin(phi);
          for (int k = 0; k < n; ++k) {
            const double a = m(k, p), b = m(k, q);
            m(k, p) = c * a - s * b;
            m(k, q) = s * a + c * b;
          }
        }
    return m;
  };
  const Eigen::Matrix<double, R, R> u = random_orthogonal(std::integral_constant<int, R>{});
  const Eigen::Matrix<double, C, C> v = random_orthogonal(std::integral_constant<int, C>{});
  Eigen::Matrix<double, R, C> d = Eigen::Matrix<double, R, C>::Zero();
  for (int i = 0; i < s.size(); ++i) d(i, i) = s(i);
  return u * d * v.transpose();
}

template <class A, class P>
void expect_moore_penrose(const A& a, const P& p, double tol) {
  const double na = a.norm(), np = p.norm();
  EXPECT_LT((a * p * a - a).norm() / na, tol) << "A A+ A = A";
  EXPECT_LT((p * a * p - p).norm() / np, tol) << "A+ A A+ = A+";
  EXPECT_LT(((a * p).transpose() - a * p).norm(), tol) << "(A A+)^T = A A+";
  EXPECT_LT(((p * a).transpose() - p * a).norm(), tol) << "(A+ A)^T = A+ A";
}

// The policies that must be an exact pseudo-inverse on a well-conditioned full-rank matrix.
struct SvdCase {
  static parallax::pinv::Svd make() { return parallax::pinv::Svd(); }
};
struct AdaptiveDlsCase {  // damping only below σ_min = 1e-2: none here
  static parallax::pinv::DampedLeastSquares make() {
    return parallax::pinv::DampedLeastSquares(0.05, 1e-2);
  }
};
struct NormalEquationsCase {
  static parallax::pinv::NormalEquations make() { return parallax::pinv::NormalEquations(); }
};
struct GuardedCase {  // the servo's default
  static parallax::pinv::Guarded make() { return parallax::pinv::Guarded(); }
};

template <class T>
class ExactPinv : public ::testing::Test {};
using ExactCases = ::testing::Types<SvdCase, AdaptiveDlsCase, NormalEquationsCase, GuardedCase>;
TYPED_TEST_SUITE(ExactPinv, ExactCases);

TYPED_TEST(ExactPinv, SatisfiesTheFourMoorePenroseIdentities) {
  const auto policy = TypeParam::make();
  for (int i = 0; i < 200; ++i) {
    Eigen::Matrix<double, 6, 1> s;
    for (int k = 0; k < 6; ++k) s(k) = ptest::uniform(0.1, 10.0);  // condition ≤ 100
    const Eigen::Matrix<double, 16, 6> a = with_singular_values<16, 6>(s);
    Eigen::Matrix<double, 6, 16> p;
    const auto info = policy.compute(a, p);
    ASSERT_EQ(info.status, Status::ok);
    EXPECT_EQ(info.rank, 6);
    // Normal equations square the condition number: 1e4 · ε · small factor.
    expect_moore_penrose(a, p, 1e-11);
    const double cond = s.maxCoeff() / s.minCoeff();
    if constexpr (std::is_same_v<TypeParam, NormalEquationsCase>) {
      // An estimate from LDLT pivots, which lie within [σ_min², σ_max²]: never above the truth.
      EXPECT_GE(info.condition, 1.0);
      EXPECT_LE(info.condition, cond * (1 + 1e-9));
    } else if constexpr (std::is_same_v<TypeParam, GuardedCase>) {
      // Bounds from trace(G) and trace(G⁻¹): never below the truth, at most K = 6 times it.
      EXPECT_GE(info.condition, cond * (1 - 1e-9));
      EXPECT_LE(info.condition, 6 * cond * (1 + 1e-9));
      EXPECT_LE(info.sigma_min, s.minCoeff() * (1 + 1e-9));
      EXPECT_GE(info.sigma_max, s.maxCoeff() * (1 - 1e-9));
    } else {
      EXPECT_NEAR(info.condition, cond, 1e-6 * cond);
    }

    Eigen::Matrix<double, 6, 1> s8 = s;
    const Eigen::Matrix<double, 8, 6> a8 = with_singular_values<8, 6>(s8);
    Eigen::Matrix<double, 6, 8> p8;
    ASSERT_EQ(policy.compute(a8, p8).status, Status::ok);
    expect_moore_penrose(a8, p8, 1e-11);

    // A wide matrix (e.g. a 6 × 8 transposed task).
    const Eigen::Matrix<double, 6, 8> w = a8.transpose();
    Eigen::Matrix<double, 8, 6> pw;
    ASSERT_EQ(policy.compute(w, pw).status, Status::ok);
    expect_moore_penrose(w, pw, 1e-11);
  }
}

TYPED_TEST(ExactPinv, FloatIsAPseudoInverseToo) {
  const auto policy = TypeParam::make();
  for (int i = 0; i < 100; ++i) {
    Eigen::Matrix<double, 6, 1> s;
    for (int k = 0; k < 6; ++k) s(k) = ptest::uniform(0.5, 5.0);  // condition ≤ 10
    const Eigen::Matrix<float, 16, 6> a = with_singular_values<16, 6>(s).cast<float>();
    Eigen::Matrix<float, 6, 16> p;
    ASSERT_EQ(policy.compute(a, p).status, Status::ok);
    // float: ε ≈ 1.2e-7; normal equations square the condition (100) → ~1e-5 with margin.
    expect_moore_penrose(a, p, 1e-4);
  }
}

TYPED_TEST(ExactPinv, RankDeficientGivesBoundedOutputAndTheRightRank) {
  const auto policy = TypeParam::make();
  for (const double tiny : {0.0, 1e-16, 1e-12, 1e-9}) {
    for (int deficient = 1; deficient <= 3; ++deficient) {
      Eigen::Matrix<double, 6, 1> s;
      for (int k = 0; k < 6; ++k) s(k) = ptest::uniform(0.5, 2.0);
      for (int k = 0; k < deficient; ++k) s(5 - k) = tiny * s(0);  // condition up to 1e16 / ∞
      const Eigen::Matrix<double, 16, 6> a = with_singular_values<16, 6>(s);
      Eigen::Matrix<double, 6, 16> p;
      const auto info = policy.compute(a, p);
      EXPECT_EQ(info.status, Status::degenerate) << tiny;
      EXPECT_EQ(info.rank, 6 - deficient) << "tiny=" << tiny << " deficient=" << deficient;
      ASSERT_TRUE(p.allFinite());
      // Bounded: far below the 1/σ_min = 1/tiny that a plain inverse would give (the
      // policies cut or damp below 1e-6 σ_max, so 1e7 is the loosest honest bound).
      EXPECT_LT(p.norm(), 1e7) << tiny;
    }
  }
}

// Interaction matrices of degenerate point sets: coincident points and collinear points.
TYPED_TEST(ExactPinv, DegenerateFeatureSetsHaveTheRankAnIndependentQrFinds) {
  const auto policy = TypeParam::make();
  auto stack = [](const Eigen::Matrix<double, 4, 3>& pts) {
    Eigen::Matrix<double, 8, 6> l;
    for (int i = 0; i < 4; ++i)
      l.middleRows<2>(2 * i) =
          parallax::point_interaction(pts(i, 0) / pts(i, 2), pts(i, 1) / pts(i, 2), pts(i, 2));
    return l;
  };
  Eigen::Matrix<double, 4, 3> same;  // four coincident points: rank 2
  same << 0.1, 0.2, 1, 0.1, 0.2, 1, 0.1, 0.2, 1, 0.1, 0.2, 1;
  Eigen::Matrix<double, 4, 3> two;  // two distinct points, each twice: rank 4
  two << 0.1, 0.2, 1, 0.1, 0.2, 1, -0.1, 0.05, 1.2, -0.1, 0.05, 1.2;
  Eigen::Matrix<double, 4, 3> line;  // four collinear 3-D points (hence collinear images)
  for (int i = 0; i < 4; ++i) line.row(i) << -0.1 + 0.07 * i, 0.05 + 0.02 * i, 0.8 + 0.1 * i;
  const int expected[] = {2, 4, -1};
  int k = 0;
  for (const auto* pts : {&same, &two, &line}) {
    const Eigen::Matrix<double, 8, 6> l = stack(*pts);
    Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 8, 6>> qr(l);
    qr.setThreshold(1e-9);
    const int reference = expected[k] >= 0 ? expected[k] : static_cast<int>(qr.rank());
    EXPECT_EQ(qr.rank(), reference) << "case " << k;
    Eigen::Matrix<double, 6, 8> p;
    const auto info = policy.compute(l, p);
    EXPECT_EQ(info.rank, reference) << "case " << k;
    EXPECT_EQ(info.status, reference < 6 ? Status::degenerate : Status::ok) << "case " << k;
    EXPECT_TRUE(p.allFinite());
    EXPECT_LT(p.norm(), 1e7);
    ++k;
  }
}

TEST(DampedLeastSquares, ConstantDampingIsTheClassicFormula) {
  const parallax::pinv::DampedLeastSquares dls(0.1);
  for (int i = 0; i < 50; ++i) {
    Eigen::Matrix<double, 16, 6> a;
    for (int r = 0; r < 16; ++r)
      for (int c = 0; c < 6; ++c) a(r, c) = ptest::gaussian(1.0);
    Eigen::Matrix<double, 6, 16> p;
    const auto info = dls.compute(a, p);
    EXPECT_EQ(info.status, Status::ok);
    EXPECT_DOUBLE_EQ(info.damping, 0.1);
    const Eigen::Matrix<double, 6, 16> ref =
        (a.transpose() * a + 0.01 * Eigen::Matrix<double, 6, 6>::Identity()).inverse() *
        a.transpose();
    EXPECT_LT((p - ref).norm() / ref.norm(), 1e-12);
  }
}

TEST(DampedLeastSquares, AdaptiveDampingBoundsTheOutputAtASingularity) {
  const double mu = 0.05, eps = 0.1;
  const parallax::pinv::DampedLeastSquares dls(mu, eps);
  // σ_min sweeping from comfortably above ε down to 0: never more than 1/(2μ) in norm-2 gain.
  for (const double smin : {1.0, 0.2, 0.12, 0.09, 0.05, 0.0577, 1e-3, 1e-8, 0.0}) {
    Eigen::Matrix<double, 6, 1> s;
    s << 3, 2, 1.5, 1, 0.8, smin;
    const Eigen::Matrix<double, 8, 6> a = with_singular_values<8, 6>(s);
    Eigen::Matrix<double, 6, 8> p;
    const auto info = dls.compute(a, p);
    const double gain = Eigen::JacobiSVD<Eigen::Matrix<double, 6, 8>>(p).singularValues()(0);
    if (smin >= eps) {
      EXPECT_EQ(info.damping, 0.0) << smin;
      EXPECT_NEAR(gain, 1.0 / std::min(0.8, smin), 1e-9) << smin;  // exact pseudo-inverse
    } else {
      EXPECT_GT(info.damping, 0.0) << smin;
      // σ/(σ² + μ²) ≤ 1/(2μ) for the μ applied, and over the whole ramp
      // μ² = μ_max²(1 − σ²/ε²) the gain peaks at 1/(2 μ_max √(1 − μ_max²/ε²)) ≈ 11.55 here.
      EXPECT_LE(gain, 1.0 / (2 * info.damping) + 1e-9) << smin;
      EXPECT_LE(gain, 1.0 / (2 * mu * std::sqrt(1 - mu * mu / (eps * eps))) + 1e-9) << smin;
    }
  }
}

// Guarded is the adaptive DLS computed another way: the same matrix, to rounding, over a
// sweep of σ_min from well-conditioned (fast path) through the damping ramp to rank loss.
TEST(Guarded, EqualsTheAdaptiveDampedLeastSquaresAcrossTheSpectrum) {
  const double mu = 0.01, eps = 0.02;
  const parallax::pinv::Guarded guarded(mu, eps);
  const parallax::pinv::DampedLeastSquares dls(mu, eps);
  int fast = 0, slow = 0;
  for (int i = 0; i < 400; ++i) {
    Eigen::Matrix<double, 6, 1> s;
    for (int k = 0; k < 5; ++k) s(k) = ptest::uniform(0.2, 5.0);
    // σ_min log-uniform in [1e-6, 1]: about a third below ε, some between ε and √6 ε (where
    // the certificate may fail although σ_min ≥ ε), the rest certified.
    s(5) = std::pow(10.0, ptest::uniform(-6.0, 0.0));
    const Eigen::Matrix<double, 16, 6> a = with_singular_values<16, 6>(s);
    Eigen::Matrix<double, 6, 16> pg, pd;
    const auto ig = guarded.compute(a, pg);
    const auto id = dls.compute(a, pd);
    // Fast path: the exact pseudo-inverse from a Cholesky of AᵀA, whose error grows as κ² ε;
    // κ ≤ 5/0.02 = 250 on that path, so 1e-10 relative is ≥ 10× the expected rounding.
    EXPECT_LT((pg - pd).norm(), 1e-10 * pd.norm()) << "σ_min " << s(5);
    EXPECT_EQ(ig.status, id.status) << s(5);
    EXPECT_EQ(ig.rank, id.rank) << s(5);
    EXPECT_DOUBLE_EQ(ig.damping, id.damping) << s(5);
    // The fast path reports the bound 1/√trace(G⁻¹), strictly below the exact σ_min.
    if (ig.sigma_min < id.sigma_min * (1 - 1e-12))
      ++fast;
    else
      ++slow;
    if (s(5) >= std::sqrt(6.0) * eps * (1 + 1e-9)) {
      EXPECT_EQ(ig.damping, 0.0);  // certified: σ_min ≥ 1/√trace(G⁻¹) ≥ ε
    }
  }
  EXPECT_GT(fast, 50);  // both paths were exercised
  EXPECT_GT(slow, 50);
}

TEST(Guarded, OutputIsBoundedAtASingularity) {
  const double mu = 0.01, eps = 0.02;
  const parallax::pinv::Guarded guarded(mu, eps);
  const double bound = std::max(1 / eps, 1 / (2 * mu * std::sqrt(1 - mu * mu / (eps * eps))));
  for (const double smin : {0.0, 1e-12, 1e-6, 1e-3, 0.005, 0.01, 0.0199, 0.021, 0.05}) {
    Eigen::Matrix<double, 6, 1> s;
    s << 3, 2, 1.5, 1, 0.8, smin;
    const Eigen::Matrix<double, 8, 6> a = with_singular_values<8, 6>(s);
    Eigen::Matrix<double, 6, 8> p;
    (void)guarded.compute(a, p);
    ASSERT_TRUE(p.allFinite());
    const double gain = Eigen::JacobiSVD<Eigen::Matrix<double, 6, 8>>(p).singularValues()(0);
    EXPECT_LE(gain, bound * (1 + 1e-9)) << smin;  // ≈ 57.7 for μ = 0.01, ε = 0.02
  }
}

template <class T>
class AnyPinv : public ::testing::Test {};
struct ConstantDlsCase {
  static parallax::pinv::DampedLeastSquares make() { return parallax::pinv::DampedLeastSquares(); }
};
using AllCases =
    ::testing::Types<SvdCase, AdaptiveDlsCase, NormalEquationsCase, ConstantDlsCase, GuardedCase>;
TYPED_TEST_SUITE(AnyPinv, AllCases);

TYPED_TEST(AnyPinv, NonFiniteInputGivesZeroNotAStaleResult) {
  const auto policy = TypeParam::make();
  for (const double bad : {std::nan(""), kInf, -kInf}) {
    Eigen::Matrix<double, 16, 6> a = Eigen::Matrix<double, 16, 6>::Random();
    a(3, 4) = bad;
    Eigen::Matrix<double, 6, 16> p = Eigen::Matrix<double, 6, 16>::Constant(7.0);  // stale
    const auto info = policy.compute(a, p);
    EXPECT_EQ(info.status, Status::non_finite_input);
    EXPECT_TRUE(p.isZero());
    Eigen::Matrix<float, 8, 6> af = Eigen::Matrix<float, 8, 6>::Random();
    af(0, 0) = static_cast<float>(bad);
    Eigen::Matrix<float, 6, 8> pf = Eigen::Matrix<float, 6, 8>::Constant(7.0f);
    EXPECT_EQ(policy.compute(af, pf).status, Status::non_finite_input);
    EXPECT_TRUE(pf.isZero());
  }
}

TYPED_TEST(AnyPinv, ZeroMatrixGivesZero) {
  const auto policy = TypeParam::make();
  const Eigen::Matrix<double, 8, 6> a = Eigen::Matrix<double, 8, 6>::Zero();
  Eigen::Matrix<double, 6, 8> p = Eigen::Matrix<double, 6, 8>::Constant(7.0);
  const auto info = policy.compute(a, p);
  EXPECT_EQ(info.rank, 0);
  EXPECT_EQ(info.status, Status::degenerate);
  EXPECT_TRUE(p.allFinite());
  EXPECT_TRUE(p.isZero());
}

// pinv::solve (x = A⁺ r without forming A⁺, as the servo applies every law) against A⁺ from
// `compute` times r: across the spectrum (both of Guarded's paths), far outside the safe scale
// range (the full scale pass), rank loss, zero, non-finite entries, float and a wide A. The
// Info must be the same to the bit; x the same to rounding.
TYPED_TEST(AnyPinv, SolveIsThePseudoInverseTimesTheVector) {
  const auto policy = TypeParam::make();
  auto check = [&](const auto& a, const auto& r, const char* what) {
    using A = std::decay_t<decltype(a)>;
    using Sc = typename A::Scalar;
    Eigen::Matrix<Sc, A::ColsAtCompileTime, A::RowsAtCompileTime> p;
    const auto ip = policy.compute(a, p);
    Eigen::Matrix<Sc, A::ColsAtCompileTime, 1> x =
        Eigen::Matrix<Sc, A::ColsAtCompileTime, 1>::Constant(Sc(7));  // stale
    const auto ix = parallax::pinv::solve(policy, a, r, x);
    EXPECT_EQ(ix.status, ip.status) << what;
    EXPECT_EQ(ix.rank, ip.rank) << what;
    EXPECT_EQ(ix.damping, ip.damping) << what;
    EXPECT_EQ(ix.sigma_min, ip.sigma_min) << what;
    EXPECT_EQ(ix.sigma_max, ip.sigma_max) << what;
    const Eigen::Matrix<Sc, A::ColsAtCompileTime, 1> ref = p * r;
    ASSERT_TRUE(x.allFinite()) << what;
    const double tol = std::is_same_v<Sc, float> ? 1e-4 : 1e-10;
    EXPECT_LE(static_cast<double>((x - ref).norm()),
              tol * static_cast<double>(p.norm() * r.norm()) + 1e-300)
        << what;
  };
  for (int i = 0; i < 200; ++i) {
    Eigen::Matrix<double, 6, 1> s;
    for (int k = 0; k < 5; ++k) s(k) = ptest::uniform(0.2, 5.0);
    s(5) = std::pow(10.0, ptest::uniform(-7.0, 0.0));
    const Eigen::Matrix<double, 16, 6> a = with_singular_values<16, 6>(s);
    const Eigen::Matrix<double, 16, 1> r = Eigen::Matrix<double, 16, 1>::Random();
    check(a, r, "16 x 6 across the spectrum");
    if (i % 20 == 0) {
      check(Eigen::Matrix<double, 16, 6>(a * 1e160), r, "scaled by 1e160");
      check(Eigen::Matrix<double, 16, 6>(a * 1e-200), r, "scaled by 1e-200");
    }
  }
  Eigen::Matrix<double, 8, 6> deficient = Eigen::Matrix<double, 8, 6>::Random();
  deficient.col(5) = deficient.col(0);
  const Eigen::Matrix<double, 8, 1> r8 = Eigen::Matrix<double, 8, 1>::Random();
  check(deficient, r8, "rank 5");
  check(Eigen::Matrix<double, 8, 6>::Zero().eval(), r8, "zero");
  check(Eigen::Matrix<float, 8, 6>(Eigen::Matrix<float, 8, 6>::Random()),
        Eigen::Matrix<float, 8, 1>(Eigen::Matrix<float, 8, 1>::Random()), "float");
  check(Eigen::Matrix<double, 4, 6>(Eigen::Matrix<double, 4, 6>::Random()),
        Eigen::Matrix<double, 4, 1>(Eigen::Matrix<double, 4, 1>::Random()), "wide 4 x 6");
  for (const double bad : {std::nan(""), kInf}) {
    Eigen::Matrix<double, 16, 6> a = Eigen::Matrix<double, 16, 6>::Random();
    a(3, 4) = bad;
    Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Constant(7.0);
    const auto info =
        parallax::pinv::solve(policy, a, Eigen::Matrix<double, 16, 1>::Random().eval(), x);
    EXPECT_EQ(info.status, Status::non_finite_input);
    EXPECT_TRUE(x.isZero()) << "no stale or non-finite result";
  }
}

TEST(PinvSolve, TheCheapPoliciesSolveWithoutFormingThePseudoInverse) {
  using parallax::pinv::has_solve;
  EXPECT_TRUE((has_solve<parallax::pinv::Guarded, double, 16, 6>::value));
  EXPECT_TRUE((has_solve<parallax::pinv::DampedLeastSquares, float, 8, 6>::value));
  EXPECT_FALSE((has_solve<parallax::pinv::Svd, double, 16, 6>::value));  // A⁺ formed, then A⁺ r
}

TEST(PinvConfig, BadParametersThrowNamingThem) {
  ptest::expect_invalid_argument([] { parallax::pinv::Svd(-1.0); }, "threshold");
  ptest::expect_invalid_argument([] { parallax::pinv::Svd(std::nan("")); }, "threshold");
  ptest::expect_invalid_argument([] { parallax::pinv::DampedLeastSquares(-0.1); }, "damping");
  ptest::expect_invalid_argument([] { parallax::pinv::DampedLeastSquares(0.1, 0.0); },
                                 "activation");
  ptest::expect_invalid_argument([] { parallax::pinv::NormalEquations(1.5); }, "threshold");
  ptest::expect_invalid_argument([] { parallax::pinv::Guarded(0.0); }, "damping");
  ptest::expect_invalid_argument([] { parallax::pinv::Guarded(0.1, 0.05); }, "activation");
  ptest::expect_invalid_argument([] { parallax::pinv::Guarded(0.01, 0.02, -1); }, "threshold");
}

// The scale exponent's integer fast path against the definition it replaced: e of
// frexp(max|A|) when outside 2^±(max_exponent/8), else 0, and "not finite" for any inf or NaN;
// over random magnitudes from denormal to near overflow, double and float.
template <class S>
void check_scale_exponent() {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> mant(-1, 1);
  std::uniform_int_distribution<int> expo(std::numeric_limits<S>::min_exponent - 24,
                                          std::numeric_limits<S>::max_exponent - 1);
  constexpr int kSafe = std::numeric_limits<S>::max_exponent / 8;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Matrix<S, 4, 3> a;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i)
        a(i, j) = std::ldexp(static_cast<S>(mant(gen)), expo(gen) / (1 + int(gen() % 3)));
    if (k % 7 == 0) a(int(gen() % 4), int(gen() % 3)) = std::numeric_limits<S>::infinity();
    if (k % 11 == 0) a(int(gen() % 4), int(gen() % 3)) = std::numeric_limits<S>::quiet_NaN();
    if (k % 13 == 0) a.setZero();
    bool finite_ref = true;
    S m = 0;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        finite_ref = finite_ref && std::isfinite(a(i, j));
        m = std::max(m, std::abs(a(i, j)));
      }
    int e_ref = 0;
    if (finite_ref && m > 0) {
      (void)std::frexp(m, &e_ref);
      if (e_ref <= kSafe && e_ref >= -kSafe) e_ref = 0;
    }
    bool finite = false;
    const int e = parallax::pinv::detail::scale_exponent(a, &finite);
    ASSERT_EQ(finite, finite_ref) << k;
    if (finite_ref) {
      ASSERT_EQ(e, e_ref) << k << " max " << m;
    }
  }
}

TEST(PinvScale, ScaleExponentFastPathAgreesWithFrexp) {
  check_scale_exponent<double>();
  check_scale_exponent<float>();
}

}  // namespace
