#pragma once
/// PT_n filter: n equal first-order lags in series, G(s) = 1 / (1 + tau s)^n,
/// the "PT2" and "PT3" elements of the seed's signal chain. Each lag is
/// discretised exactly for a zero-order-held input (y += (1 - e^(-T/tau)) (u - y)):
/// each stage is the sampled version of its continuous lag at any rate, the
/// cascade is not (a stage's output is not held between samples): for T = tau
/// the PT2's step response after one sample is 0.400, the continuous 0.264.
/// Poles and DC gain are exact.
/// Fixed size, no allocation.
#include <cmath>

#include <Eigen/Core>

namespace dribble {

template <int Dim, int Order>
class LagFilter {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;
  static constexpr int kStateSize = Dim * Order;

  LagFilter() = default;
  LagFilter(double time_constant, double sample_time)
      : gain_(1.0 - std::exp(-sample_time / time_constant)) {}

  /// All lags at `value` (a filter that has been fed `value` for ever).
  void Reset(const Vector& value) { stages_.colwise() = value; }
  /// Feeds one sample; returns the output after it.
  const Vector& Update(const Vector& input) {
    stages_.col(0) += gain_ * (input - stages_.col(0));
    for (int k = 1; k < Order; ++k) stages_.col(k) += gain_ * (stages_.col(k - 1) - stages_.col(k));
    output_ = stages_.col(Order - 1);
    return output_;
  }
  const Vector& output() const { return output_; }
  double gain() const { return gain_; }

  /// The filter state, stage by stage (for the closed-loop return map).
  void GetState(double* out) const { Eigen::Map<Eigen::Matrix<double, Dim, Order>>{out} = stages_; }
  void SetState(const double* in) {
    stages_ = Eigen::Map<const Eigen::Matrix<double, Dim, Order>>(in);
    output_ = stages_.col(Order - 1);
  }

 private:
  double gain_ = 1.0;
  Eigen::Matrix<double, Dim, Order> stages_ = Eigen::Matrix<double, Dim, Order>::Zero();
  Vector output_ = Vector::Zero();
};

}  // namespace dribble
