#pragma once
// Functions of time over one integrator step from their exact values at a few points: the polynomial
// of degree n <= 10 through them at the n + 1 Chebyshev-Lobatto points of the step, evaluated in
// barycentric form (stable, and exact at the points). The recorder takes the samples of a long step from
// it instead of evaluating each one (core/shaping_recorder.h), with n = 2 q for a step of CVODE's order q.
// A polynomial of degree <= n is reproduced to rounding; any other function is tested at two
// checkPoint()s, which sample the error but cannot bound it.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace rheo {

class StepFit {
public:
  static constexpr int kMaxDegree = 10;  // 2 q for CVODE's highest order q = 5 (shaping_recorder.cpp)
  static constexpr int kChecks = 2;

  /// degree + 1 nodes on [t0, t1] (s) for `fields` values each, 2 <= degree <= kMaxDegree; the values are
  /// then set through values(j), and evaluate() reads them.
  void reset(double t0, double t1, int degree, int fields) {
    if (degree < 2 || degree > kMaxDegree) throw std::invalid_argument("StepFit: degree out of range");
    degree_ = degree;
    fields_ = fields;
    mid_ = 0.5 * (t0 + t1);
    half_ = 0.5 * (t1 - t0);
    for (int j = 0; j <= degree_; ++j) nodes_[j] = at(std::numbers::pi * j / degree_);
    values_.assign(static_cast<size_t>(points()) * static_cast<size_t>(fields), 0.0);
  }
  int points() const { return degree_ + 1; }
  /// Node j (s), from t1 down to t0.
  double node(int j) const { return nodes_[j]; }
  /// Between two nodes, one in each half of the step, mirror images. The error of the interpolant of f is
  /// f[nodes, t] w(t), and |w| ~ sin(theta) |sin(n theta)| (t = mid + half cos theta) is largest
  /// between the middle nodes and small near the ends. The first check lies between nodes j and j + 1,
  /// j = max(n/2 - 2, n/4): degree 10 between 3 and 4 (and 6 and 7), 8: 2 and 3, 6: 1 and 2, 4: 1 and 2,
  /// 2: 0 and 1. There sin(theta) is 0.89, 0.83, 0.71, 0.92 and 0.71; off the middle intervals (for
  /// n >= 6), so that a function varying faster near either end is seen too.
  double checkPoint(int k) const {
    static_assert(kChecks == 2, "one check per half of the step");
    const int first = std::max(degree_ / 2 - 2, degree_ / 4);
    const int j = k == 0 ? first : degree_ - 1 - first;
    return at(std::numbers::pi * (j + 0.5) / degree_);
  }
  double* values(int j) { return values_.data() + index(j, 0); }
  /// All fields at t in [t0, t1] into out.
  void evaluate(double t, double* out) const {
    double weight[kMaxDegree + 1];
    double total = 0.0;
    for (int j = 0; j <= degree_; ++j) {
      const double d = t - nodes_[j];
      if (d == 0.0) {  // on a node: its values, exactly
        for (int f = 0; f < fields_; ++f) out[f] = values_[index(j, f)];
        return;
      }
      // Barycentric weights of the Chebyshev-Lobatto points: (-1)^j, halved at both ends.
      weight[j] = ((j % 2 == 0) ? 1.0 : -1.0) * ((j == 0 || j == degree_) ? 0.5 : 1.0) / d;
      total += weight[j];
    }
    for (int j = 0; j <= degree_; ++j) weight[j] /= total;
    // out = V w, V the fields x points matrix of the values (column-major: node-major storage), as one
    // vectorised matrix-vector product.
    Eigen::Map<Eigen::VectorXd>(out, fields_).noalias() =
        Eigen::Map<const Eigen::MatrixXd>(values_.data(), fields_, points()) *
        Eigen::Map<const Eigen::VectorXd>(weight, points());
  }

private:
  double at(double angle) const { return mid_ + half_ * std::cos(angle); }
  size_t index(int node, int field) const {  // of a value in values_
    return static_cast<size_t>(node) * static_cast<size_t>(fields_) + static_cast<size_t>(field);
  }
  int degree_ = kMaxDegree;
  int fields_ = 0;
  double mid_ = 0.0, half_ = 0.0;      // s, the step's middle and half its length
  double nodes_[kMaxDegree + 1] = {};  // s
  std::vector<double> values_;         // node-major: values_[j * fields_ + f]
};

}  // namespace rheo
