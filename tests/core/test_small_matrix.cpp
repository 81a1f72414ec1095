// detail/small_matrix.hpp against constructed ground truth: A = Q diag(λ) Qᵀ with known λ and
// a random orthogonal Q (a product of Givens rotations), so no other solver is the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "parallax/detail/small_matrix.hpp"

namespace {

using parallax::detail::gram_nt;
using parallax::detail::gram_tn;
using parallax::detail::ldlt_in_place;
using parallax::detail::mul;
using parallax::detail::mul_nt;
using parallax::detail::mul_tn;
using parallax::detail::symmetric_eigen;
using parallax::detail::thin_svd;
using parallax::detail::unit_lower_inverse;

template <class S, int K>
Eigen::Matrix<S, K, K> random_orthogonal(std::mt19937_64& gen) {
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  Eigen::Matrix<S, K, K> q = Eigen::Matrix<S, K, K>::Identity();
  for (int rep = 0; rep < 3; ++rep)
    for (int p = 0; p < K; ++p)
      for (int r = p + 1; r < K; ++r) {
        const S c = static_cast<S>(std::cos(angle(gen))), s = std::sqrt(S(1) - c * c);
        for (int k = 0; k < K; ++k) {
          const S a = q(k, p), b = q(k, r);
          q(k, p) = c * a - s * b;
          q(k, r) = s * a + c * b;
        }
      }
  return q;
}

template <class S, int K>
void check_eigen(const std::vector<double>& spectrum, std::mt19937_64& gen, S tol) {
  Eigen::Matrix<S, K, 1> truth;
  for (int i = 0; i < K; ++i) truth(i) = static_cast<S>(spectrum[static_cast<std::size_t>(i)]);
  const Eigen::Matrix<S, K, K> q = random_orthogonal<S, K>(gen);
  const Eigen::Matrix<S, K, K> a = q * truth.asDiagonal() * q.transpose();
  Eigen::Matrix<S, K, 1> lambda;
  Eigen::Matrix<S, K, K> v;
  const int sweeps = symmetric_eigen(a, lambda, v);
  ASSERT_GE(sweeps, 0) << "did not converge";
  EXPECT_LE(sweeps, 12);
  const S scale = truth.cwiseAbs().maxCoeff();
  std::vector<S> got(lambda.data(), lambda.data() + K), want(truth.data(), truth.data() + K);
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  for (int i = 0; i < K; ++i) EXPECT_NEAR(got[i], want[i], tol * scale) << "eigenvalue " << i;
  const Eigen::Matrix<S, K, K> residual = a * v - v * lambda.asDiagonal();
  EXPECT_LE(residual.cwiseAbs().maxCoeff(), tol * scale);
  const Eigen::Matrix<S, K, K> vtv = v.transpose() * v;
  EXPECT_LE((vtv - Eigen::Matrix<S, K, K>::Identity()).cwiseAbs().maxCoeff(), tol);
}

template <class S, int K>
void check_all_spectra(S tol) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> random(K), clustered(K), psd(K);
    for (int i = 0; i < K; ++i) {
      random[static_cast<std::size_t>(i)] = u(gen);
      clustered[static_cast<std::size_t>(i)] = 1.0 + 1e-7 * i;  // nearly equal eigenvalues
      psd[static_cast<std::size_t>(i)] = std::pow(10.0, -i);    // a Gram matrix's spread
    }
    check_eigen<S, K>(random, gen, tol);
    check_eigen<S, K>(clustered, gen, tol);
    check_eigen<S, K>(psd, gen, tol);
  }
}

TEST(SmallMatrix, JacobiEigenOfConstructedSpectraEvenAndOddSizes) {
  check_all_spectra<double, 1>(1e-13);
  check_all_spectra<double, 2>(1e-13);
  check_all_spectra<double, 3>(1e-13);
  check_all_spectra<double, 5>(1e-13);
  check_all_spectra<double, 6>(1e-13);
  check_all_spectra<double, 7>(1e-13);
  check_all_spectra<float, 6>(2e-5f);
}

template <class S, int R, int C>
void check_svd(const std::vector<double>& singular, std::mt19937_64& gen, S tol) {
  const Eigen::Matrix<S, R, R> qu = random_orthogonal<S, R>(gen);
  const Eigen::Matrix<S, C, C> qv = random_orthogonal<S, C>(gen);
  Eigen::Matrix<S, R, C> d = Eigen::Matrix<S, R, C>::Zero();
  for (int i = 0; i < C; ++i) d(i, i) = static_cast<S>(singular[static_cast<std::size_t>(i)]);
  const Eigen::Matrix<S, R, C> a = qu * d * qv.transpose();
  Eigen::Matrix<S, R, C> u;
  Eigen::Matrix<S, C, 1> sigma;
  Eigen::Matrix<S, C, C> v;
  ASSERT_GE(thin_svd(a, u, sigma, v), 0) << "did not converge";
  S scale = S(0);
  for (double x : singular) scale = std::max(scale, static_cast<S>(x));
  std::vector<S> got(sigma.data(), sigma.data() + C), want;
  for (double x : singular) want.push_back(static_cast<S>(x));
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  for (int i = 0; i < C; ++i) EXPECT_NEAR(got[i], want[i], tol * scale) << "sigma " << i;
  const Eigen::Matrix<S, R, C> back = u * sigma.asDiagonal() * v.transpose();
  EXPECT_LE((back - a).cwiseAbs().maxCoeff(), tol * scale) << "A = U S Vt";
  const Eigen::Matrix<S, C, C> vtv = v.transpose() * v;
  EXPECT_LE((vtv - Eigen::Matrix<S, C, C>::Identity()).cwiseAbs().maxCoeff(), tol);
  for (int j = 0; j < C; ++j) {  // u_j unit for σ_j clearly above the noise floor, else zero
    if (sigma(j) > S(1e3) * tol * scale) {
      EXPECT_NEAR(u.col(j).norm(), S(1), tol * S(10));
    }
    for (int k = 0; k < C; ++k) {
      if (k != j && sigma(j) > S(1e3) * tol * scale && sigma(k) > S(1e3) * tol * scale) {
        EXPECT_NEAR(u.col(j).dot(u.col(k)), S(0), S(1e3) * tol) << j << "," << k;
      }
    }
  }
}

template <class S, int R, int C>
void check_all_svds(S tol) {
  std::mt19937_64 gen(21);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<double> random(C), spread(C), deficient(C), equal(C, 2.0);
    for (int i = 0; i < C; ++i) {
      random[static_cast<std::size_t>(i)] = u(gen);
      spread[static_cast<std::size_t>(i)] = std::pow(10.0, -i);
      deficient[static_cast<std::size_t>(i)] = i < C / 2 ? 1.0 + i : 0.0;  // rank C/2
    }
    check_svd<S, R, C>(random, gen, tol);
    check_svd<S, R, C>(spread, gen, tol);
    check_svd<S, R, C>(deficient, gen, tol);
    check_svd<S, R, C>(equal, gen, tol);
  }
}

TEST(SmallMatrix, OneSidedJacobiSvdOfConstructedMatrices) {
  check_all_svds<double, 16, 6>(1e-13);
  check_all_svds<double, 8, 6>(1e-13);
  check_all_svds<double, 6, 6>(1e-13);
  check_all_svds<double, 7, 3>(1e-13);
  check_all_svds<double, 1, 1>(1e-13);
  check_all_svds<float, 16, 6>(3e-5f);
}

TEST(SmallMatrix, OneSidedJacobiSvdOfZeroMatrix) {
  Eigen::Matrix<double, 8, 6> u;
  Eigen::Matrix<double, 6, 1> sigma;
  Eigen::Matrix<double, 6, 6> v;
  EXPECT_EQ(thin_svd(Eigen::Matrix<double, 8, 6>::Zero().eval(), u, sigma, v), 0);
  EXPECT_TRUE(sigma.isZero());
  EXPECT_TRUE(u.isZero());
  EXPECT_TRUE(v.isIdentity());
}

TEST(SmallMatrix, JacobiEigenOfDiagonalAndZeroMatrices) {
  Eigen::Matrix<double, 6, 1> lambda;
  Eigen::Matrix<double, 6, 6> v;
  const Eigen::Matrix<double, 6, 6> zero = Eigen::Matrix<double, 6, 6>::Zero();
  EXPECT_EQ(symmetric_eigen(zero, lambda, v), 0);
  EXPECT_TRUE(lambda.isZero());
  EXPECT_TRUE(v.isIdentity());
  Eigen::Matrix<double, 6, 6> d = Eigen::Matrix<double, 6, 6>::Zero();
  d.diagonal() << 3, -1, 0, 7, 2, 5;
  EXPECT_EQ(symmetric_eigen(d, lambda, v), 0);
  EXPECT_EQ(lambda, d.diagonal());
}

TEST(SmallMatrix, LdltAndUnitTriangularInverseOfSpdMatrices) {
  std::mt19937_64 gen(5);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 9, 6> a;
    for (int i = 0; i < a.size(); ++i) a(i) = n(gen);
    const Eigen::Matrix<double, 6, 6> g = a.transpose() * a;  // SPD with probability 1
    Eigen::Matrix<double, 6, 6> f = g;
    Eigen::Matrix<double, 6, 1> inv_d;
    ASSERT_TRUE(ldlt_in_place(f, inv_d));
    Eigen::Matrix<double, 6, 6> l = Eigen::Matrix<double, 6, 6>::Identity();
    for (int j = 0; j < 6; ++j)
      for (int i = j + 1; i < 6; ++i) l(i, j) = f(i, j);
    const Eigen::Matrix<double, 6, 6> d = inv_d.cwiseInverse().asDiagonal();
    EXPECT_LE((l * d * l.transpose() - g).cwiseAbs().maxCoeff(), 1e-12 * g.cwiseAbs().maxCoeff());
    EXPECT_TRUE((inv_d.array() > 0).all());
    Eigen::Matrix<double, 6, 6> li;
    unit_lower_inverse(f, li);  // reads only the strict lower triangle
    EXPECT_TRUE(li.isLowerTriangular());
    EXPECT_EQ(li.diagonal(), (Eigen::Matrix<double, 6, 1>::Ones()));
    EXPECT_LE((li * l - Eigen::Matrix<double, 6, 6>::Identity()).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(SmallMatrix, LdltRefusesIndefiniteSingularAndNonFinite) {
  Eigen::Matrix<double, 3, 3> m;
  Eigen::Matrix<double, 3, 1> inv_d;
  m << 1, 2, 0, 2, 1, 0, 0, 0, 1;  // eigenvalues 3, −1, 1
  EXPECT_FALSE(ldlt_in_place(m, inv_d));
  m << 1, 1, 0, 1, 1, 0, 0, 0, 1;  // singular
  EXPECT_FALSE(ldlt_in_place(m, inv_d));
  m = Eigen::Matrix<double, 3, 3>::Identity();
  m(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ldlt_in_place(m, inv_d));
  m = Eigen::Matrix<double, 3, 3>::Identity();
  m(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ldlt_in_place(m, inv_d));
}

TEST(SmallMatrix, ProductsMatchTheirDefinitions) {
  std::mt19937_64 gen(9);
  std::normal_distribution<double> n(0, 1);
  Eigen::Matrix<double, 4, 3> a;
  Eigen::Matrix<double, 3, 5> b;
  Eigen::Matrix<double, 4, 5> c;
  Eigen::Matrix<double, 5, 3> bt;
  for (int i = 0; i < a.size(); ++i) a(i) = n(gen);
  for (int i = 0; i < b.size(); ++i) b(i) = n(gen);
  bt = b.transpose();
  Eigen::Matrix<double, 4, 5> out;
  mul(a, b, out);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 5; ++j) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += a(i, k) * b(k, j);
      EXPECT_NEAR(out(i, j), sum, 1e-14);
    }
  mul_nt(a, bt, c);
  EXPECT_LE((c - out).cwiseAbs().maxCoeff(), 1e-14);
  Eigen::Matrix<double, 3, 4> at = a.transpose();
  mul_tn(at, b, c);
  EXPECT_LE((c - out).cwiseAbs().maxCoeff(), 1e-14);
  Eigen::Matrix<double, 3, 3> g1, g1_ref;
  gram_tn(a, g1);
  g1_ref = a.transpose() * a;
  EXPECT_LE((g1 - g1_ref).cwiseAbs().maxCoeff(), 1e-14);
  Eigen::Matrix<double, 4, 4> g2, g2_ref;
  gram_nt(a, g2);
  g2_ref = a * a.transpose();
  EXPECT_LE((g2 - g2_ref).cwiseAbs().maxCoeff(), 1e-14);
}

}  // namespace
