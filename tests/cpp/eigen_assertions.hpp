#pragma once
// Eigen-aware GoogleTest assertions in the style of manif's eigen_gtest.h:
//
//   EXPECT_EIGEN_EQ(a, b)         same shape and every coefficient bit for bit
//   EXPECT_EIGEN_NEAR(a, b, tol)  same shape and |a - b| <= tol coefficient-wise
//
// (and ASSERT_ forms). On failure both sides are printed with their shapes,
// at full precision, with the first offending coefficient.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <span>
#include <sstream>
#include <string>

namespace treevo::testing {

// A copy of a span as an Eigen vector, so weights() can be compared with EXPECT_EIGEN_*.
inline Eigen::VectorXd to_eigen(std::span<const double> xs) {
  return Eigen::Map<const Eigen::VectorXd>(xs.data(), static_cast<Eigen::Index>(xs.size()));
}

// A view of an Eigen vector for the std::span APIs (set_weights).
inline std::span<const double> as_span(const Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

namespace detail {

template <class D>
std::string shape(const Eigen::DenseBase<D>& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

template <class D>
std::string dump(const Eigen::DenseBase<D>& m) {
  static const Eigen::IOFormat format(Eigen::FullPrecision, 0, ", ", "\n", "  [", "]");
  std::ostringstream out;
  out << m.derived().template cast<double>().format(format);
  return out.str();
}

template <class A, class B>
::testing::AssertionResult describe_failure(const char* a_expr, const char* b_expr, const Eigen::DenseBase<A>& a,
                                            const Eigen::DenseBase<B>& b, const std::string& problem) {
  return ::testing::AssertionFailure() << problem << "\n"
                                       << a_expr << " (" << shape(a) << ") is\n"
                                       << dump(a) << "\n"
                                       << b_expr << " (" << shape(b) << ") is\n"
                                       << dump(b);
}

inline std::string at(Eigen::Index i, Eigen::Index j) {
  return "(" + std::to_string(i) + ", " + std::to_string(j) + ")";
}

inline std::string full(double x) {
  std::ostringstream out;
  out << std::setprecision(17) << x;
  return out.str();
}

// The shapes, then every coefficient column by column: `problem(x, y, i, j)`
// describes what is wrong with a pair, or returns "" when it passes.
template <class A, class B, class Problem>
::testing::AssertionResult compare(const char* a_expr, const char* b_expr, const Eigen::DenseBase<A>& a,
                                   const Eigen::DenseBase<B>& b, Problem&& problem) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return describe_failure(a_expr, b_expr, a, b, "shapes differ: " + shape(a) + " vs " + shape(b));
  const Eigen::MatrixXd ma = a.derived().template cast<double>();
  const Eigen::MatrixXd mb = b.derived().template cast<double>();
  for (Eigen::Index j = 0; j < ma.cols(); ++j)
    for (Eigen::Index i = 0; i < ma.rows(); ++i)
      if (const std::string p = problem(ma(i, j), mb(i, j), i, j); !p.empty())
        return describe_failure(a_expr, b_expr, a, b, p);
  return ::testing::AssertionSuccess();
}

}  // namespace detail

// Bit-for-bit: 0.0 and -0.0 differ, a NaN equals only the same NaN.
template <class A, class B>
::testing::AssertionResult EigenEqual(const char* a_expr, const char* b_expr, const Eigen::DenseBase<A>& a,
                                      const Eigen::DenseBase<B>& b) {
  return detail::compare(a_expr, b_expr, a, b, [](double x, double y, Eigen::Index i, Eigen::Index j) {
    if (std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y)) return std::string();
    return "first difference at " + detail::at(i, j) + ": " + detail::full(x) + " vs " + detail::full(y);
  });
}

template <class A, class B>
::testing::AssertionResult EigenNear(const char* a_expr, const char* b_expr, const char* tol_expr,
                                     const Eigen::DenseBase<A>& a, const Eigen::DenseBase<B>& b, double tol) {
  return detail::compare(a_expr, b_expr, a, b, [&](double x, double y, Eigen::Index i, Eigen::Index j) {
    if (std::abs(x - y) <= tol) return std::string();  // written so that a NaN on either side fails
    return "at " + detail::at(i, j) + ": |" + detail::full(x) + " - " + detail::full(y) + "| = " +
           detail::full(std::abs(x - y)) + " > " + tol_expr + " = " + detail::full(tol);
  });
}

}  // namespace treevo::testing

#define EXPECT_EIGEN_EQ(a, b) EXPECT_PRED_FORMAT2(::treevo::testing::EigenEqual, a, b)
#define ASSERT_EIGEN_EQ(a, b) ASSERT_PRED_FORMAT2(::treevo::testing::EigenEqual, a, b)
#define EXPECT_EIGEN_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::treevo::testing::EigenNear, a, b, tol)
#define ASSERT_EIGEN_NEAR(a, b, tol) ASSERT_PRED_FORMAT3(::treevo::testing::EigenNear, a, b, tol)
