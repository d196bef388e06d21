// Forward-mode second-order automatic differentiation: a scalar that carries its value,
// gradient and Hessian with respect to N seed variables. Used to take exact second
// derivatives of the RK4 step through the same templated code (vehicle_model.h) that
// computes its values, so value, Jacobian and Hessian can never disagree.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace dnmpc {

template <int N>
struct SecondOrder {
  using Gradient = Eigen::Matrix<double, N, 1>;
  using Hessian = Eigen::Matrix<double, N, N>;

  double value = 0.0;
  Gradient gradient = Gradient::Zero();
  Hessian hessian = Hessian::Zero();

  SecondOrder() = default;
  SecondOrder(double v) : value(v) {}  // NOLINT(google-explicit-constructor): constants mix in
  static SecondOrder variable(double v, int index) {
    SecondOrder s(v);
    s.gradient(index) = 1.0;
    return s;
  }

  SecondOrder& operator+=(const SecondOrder& o) {
    value += o.value;
    gradient += o.gradient;
    hessian += o.hessian;
    return *this;
  }
  SecondOrder& operator-=(const SecondOrder& o) {
    value -= o.value;
    gradient -= o.gradient;
    hessian -= o.hessian;
    return *this;
  }
  SecondOrder& operator*=(double c) {
    value *= c;
    gradient *= c;
    hessian *= c;
    return *this;
  }
  SecondOrder& operator/=(double c) { return *this *= (1.0 / c); }
};

template <int N>
SecondOrder<N> operator+(SecondOrder<N> a, const SecondOrder<N>& b) { return a += b; }
template <int N>
SecondOrder<N> operator-(SecondOrder<N> a, const SecondOrder<N>& b) { return a -= b; }
template <int N>
SecondOrder<N> operator-(SecondOrder<N> a) { return a *= -1.0; }
// A constant added: only the value moves.
template <int N>
SecondOrder<N> operator+(SecondOrder<N> a, double c) {
  a.value += c;
  return a;
}
template <int N>
SecondOrder<N> operator+(double c, SecondOrder<N> a) { return a + c; }
template <int N>
SecondOrder<N> operator-(SecondOrder<N> a, double c) { return a + (-c); }
template <int N>
SecondOrder<N> operator*(SecondOrder<N> a, double c) { return a *= c; }
template <int N>
SecondOrder<N> operator*(double c, SecondOrder<N> a) { return a *= c; }
template <int N>
SecondOrder<N> operator/(SecondOrder<N> a, double c) { return a /= c; }

template <int N>
SecondOrder<N> operator*(const SecondOrder<N>& a, const SecondOrder<N>& b) {
  SecondOrder<N> r;
  r.value = a.value * b.value;
  r.gradient = a.value * b.gradient + b.value * a.gradient;
  r.hessian = a.value * b.hessian + b.value * a.hessian;
  r.hessian.noalias() += a.gradient * b.gradient.transpose();
  r.hessian.noalias() += b.gradient * a.gradient.transpose();
  return r;
}

// f(a) for a scalar function with first and second derivatives d1, d2 at a.value.
template <int N>
SecondOrder<N> applyChain(const SecondOrder<N>& a, double f, double d1, double d2) {
  SecondOrder<N> r;
  r.value = f;
  r.gradient = d1 * a.gradient;
  r.hessian = d1 * a.hessian;
  r.hessian.noalias() += d2 * a.gradient * a.gradient.transpose();
  return r;
}

template <int N>
SecondOrder<N> cos(const SecondOrder<N>& a) {
  const double c = std::cos(a.value);
  return applyChain(a, c, -std::sin(a.value), -c);
}
template <int N>
SecondOrder<N> sin(const SecondOrder<N>& a) {
  const double s = std::sin(a.value);
  return applyChain(a, s, std::cos(a.value), -s);
}

}  // namespace dnmpc

namespace Eigen {
// Lets Eigen matrices hold SecondOrder scalars.
template <int N>
struct NumTraits<dnmpc::SecondOrder<N>> : NumTraits<double> {
  using Real = dnmpc::SecondOrder<N>;
  using NonInteger = dnmpc::SecondOrder<N>;
  using Nested = dnmpc::SecondOrder<N>;
  using Literal = dnmpc::SecondOrder<N>;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = N * N,
         AddCost = N * N, MulCost = 3 * N * N };
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<dnmpc::SecondOrder<N>, double, BinaryOp> {
  using ReturnType = dnmpc::SecondOrder<N>;
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, dnmpc::SecondOrder<N>, BinaryOp> {
  using ReturnType = dnmpc::SecondOrder<N>;
};
}  // namespace Eigen
