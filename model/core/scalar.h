#pragma once
/// Scalar types the right-hand side is instantiated with: double for the
/// integrator, and a forward-mode dual number for exact Jacobians, saltation
/// matrices and sensitivities.
///
/// Why not Eigen's AutoDiffScalar: it allows derivative vectors of different
/// sizes (constants have none) and, inside Eigen's expression templates,
/// cannot make them coherent (cross products of a constant hand velocity with
/// a state-dependent vector assert). Dual<N> always carries N derivatives in
/// fixed-size storage: no heap, vectorised, no size mismatch possible.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dribble {

template <int N>
struct Dual {
  using Derivatives = Eigen::Matrix<double, N, 1>;
  double v = 0.0;
  Derivatives d = Derivatives::Zero();

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: implicit, constants mix freely
  /// From any expression of the derivatives, evaluated straight into d (no
  /// zeroed temporary: the operators below build their results this way,
  /// which took the 6-DoF sensitivity right-hand side's Dual copies from
  /// 14 % of a solve to a few).
  template <class Expr>
  Dual(double value, const Eigen::MatrixBase<Expr>& derivatives) : v(value), d(derivatives) {}
  /// The independent variable number `index` with value `value`.
  static Dual Variable(double value, int index) {
    Dual x(value);
    x.d[index] = 1.0;
    return x;
  }
  double value() const { return v; }
  const Derivatives& derivatives() const { return d; }

  Dual& operator+=(const Dual& o) {
    v += o.v;
    d += o.d;
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    d -= o.d;
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    d = d * o.v + o.d * v;
    v *= o.v;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    const double inv = 1.0 / o.v;
    d = (d - o.d * (v * inv)) * inv;
    v *= inv;
    return *this;
  }
};

template <int N>
Dual<N> operator-(const Dual<N>& a) {
  return {-a.v, -a.d};
}
template <int N>
Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  return {a.v + b.v, a.d + b.d};
}
template <int N>
Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  return {a.v - b.v, a.d - b.d};
}
template <int N>
Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  return {a.v * b.v, a.d * b.v + b.d * a.v};
}
template <int N>
Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  const double inv = 1.0 / b.v;
  const double q = a.v * inv;
  return {q, (a.d - b.d * q) * inv};
}
template <int N>
Dual<N> operator+(const Dual<N>& a, double b) {
  return {a.v + b, a.d};
}
template <int N>
Dual<N> operator+(double b, const Dual<N>& a) {
  return {a.v + b, a.d};
}
template <int N>
Dual<N> operator-(const Dual<N>& a, double b) {
  return {a.v - b, a.d};
}
template <int N>
Dual<N> operator-(double b, const Dual<N>& a) {
  return {b - a.v, -a.d};
}
template <int N>
Dual<N> operator*(const Dual<N>& a, double b) {
  return {a.v * b, a.d * b};
}
template <int N>
Dual<N> operator*(double b, const Dual<N>& a) {
  return {a.v * b, a.d * b};
}
template <int N>
Dual<N> operator/(const Dual<N>& a, double b) {
  return {a.v / b, a.d / b};
}
template <int N>
Dual<N> operator/(double b, const Dual<N>& a) {
  const double q = b / a.v;
  return {q, a.d * (-q / a.v)};
}
template <int N>
bool operator<(const Dual<N>& a, const Dual<N>& b) {
  return a.v < b.v;
}
template <int N>
bool operator>(const Dual<N>& a, const Dual<N>& b) {
  return a.v > b.v;
}

template <int N>
Dual<N> sin(const Dual<N>& a) {
  return {std::sin(a.v), a.d * std::cos(a.v)};
}
template <int N>
Dual<N> cos(const Dual<N>& a) {
  return {std::cos(a.v), a.d * -std::sin(a.v)};
}
template <int N>
Dual<N> exp(const Dual<N>& a) {
  const double e = std::exp(a.v);
  return {e, a.d * e};
}
template <int N>
Dual<N> log(const Dual<N>& a) {
  return {std::log(a.v), a.d / a.v};
}
template <int N>
Dual<N> sqrt(const Dual<N>& a) {
  const double s = std::sqrt(a.v);
  return {s, a.d * (0.5 / s)};
}
template <int N>
Dual<N> pow(const Dual<N>& a, double p) {
  const double y = std::pow(a.v, p);
  return {y, a.d * (p * std::pow(a.v, p - 1.0))};
}
template <int N>
Dual<N> abs(const Dual<N>& a) {
  return a.v < 0.0 ? -a : a;
}

/// Largest number of independent directions a Jacobian needs: 6-DoF ball with
/// both bristle states (17) + impedance hand (6) + time (1).
inline constexpr int kMaxDerivatives = 24;
/// The 1-DoF ball (2) + time, the return map's most frequent case: its
/// Jacobian in Dual<3> costs a third of Dual<6> (0.7 against 2.2 us, 9 % of
/// a sensitivity period); larger states use Dual<24>.
inline constexpr int kSmallDerivatives = 3;

/// Largest integrator state: 6-DoF closed loop (17 ball + 6 impedance hand +
/// 15 servo and set-point entries) with room to spare.
inline constexpr int kMaxStateSize = 48;

/// Forward sensitivities of the 6-DoF return map (9 to 11 columns, plus a
/// few parameter directions) as directional derivatives in one pass.
inline constexpr int kMediumDerivatives = 12;
using AutoDiff = Dual<kMaxDerivatives>;
using MediumAutoDiff = Dual<kMediumDerivatives>;
using SmallAutoDiff = Dual<kSmallDerivatives>;

template <class T>
using Vec2 = Eigen::Matrix<T, 2, 1>;
template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

inline double Value(double x) { return x; }
template <int N>
double Value(const Dual<N>& x) {
  return x.v;
}

/// |v| regularised at the origin, sqrt(v.v + eps^2) - eps: exact to first order
/// away from zero (error < eps) and differentiable at zero slip, where the
/// plain norm has no derivative (LuGre terms use |v_r|).
template <class T, int M>
T SmoothNorm(const Eigen::Matrix<T, M, 1>& v, double eps) {
  using std::sqrt;
  return sqrt(v.squaredNorm() + T(eps * eps)) - T(eps);
}

}  // namespace dribble

namespace Eigen {

template <int N>
struct NumTraits<dribble::Dual<N>> : NumTraits<double> {
  using Real = dribble::Dual<N>;
  using NonInteger = dribble::Dual<N>;
  using Nested = dribble::Dual<N>;
  using Literal = dribble::Dual<N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 2 * N,
    MulCost = 3 * N
  };
};

template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<dribble::Dual<N>, double, BinaryOp> {
  using ReturnType = dribble::Dual<N>;
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, dribble::Dual<N>, BinaryOp> {
  using ReturnType = dribble::Dual<N>;
};

}  // namespace Eigen
