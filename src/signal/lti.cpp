#include "cybercue/signal/lti.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace cybercue::signal {
namespace {

std::vector<double> TrimLeadingZeros(const std::vector<double>& p) {
  size_t i = 0;
  while (i + 1 < p.size() && p[i] == 0.0) ++i;
  return {p.begin() + static_cast<long>(i), p.end()};
}

}  // namespace

void ValidateTransferFunction(const TransferFunction& tf) {
  if (tf.num.empty()) throw std::invalid_argument("numerator is empty");
  if (tf.den.empty()) throw std::invalid_argument("denominator is empty");
  for (double c : tf.num)
    if (!std::isfinite(c)) throw std::invalid_argument("numerator has a non-finite coefficient");
  for (double c : tf.den)
    if (!std::isfinite(c)) throw std::invalid_argument("denominator has a non-finite coefficient");
  if (tf.den.front() == 0.0) throw std::invalid_argument("leading denominator coefficient is zero");
  const auto num = TrimLeadingZeros(tf.num);
  if (num.size() > tf.den.size())
    throw std::invalid_argument("improper transfer function: numerator degree " + std::to_string(num.size() - 1) +
                                " > denominator degree " + std::to_string(tf.den.size() - 1));
}

std::vector<double> PolyMul(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> r(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

TransferFunction Series(const TransferFunction& a, const TransferFunction& b) {
  return {PolyMul(a.num, b.num), PolyMul(a.den, b.den)};
}

TransferFunction Scale(const TransferFunction& a, double k) {
  TransferFunction r = a;
  for (double& c : r.num) c *= k;
  return r;
}

std::complex<double> Evaluate(const TransferFunction& tf, std::complex<double> s) {
  auto horner = [&](const std::vector<double>& p) {
    std::complex<double> acc = 0.0;
    for (double c : p) acc = acc * s + c;
    return acc;
  };
  return horner(tf.num) / horner(tf.den);
}

StateSpace Realize(const TransferFunction& tf) {
  ValidateTransferFunction(tf);
  const int n = static_cast<int>(tf.den.size()) - 1;
  const double a0 = tf.den.front();
  // Pad numerator to length n+1 (descending), normalise by a0.
  std::vector<double> b(n + 1, 0.0);
  const auto num = TrimLeadingZeros(tf.num);
  for (size_t i = 0; i < num.size(); ++i) b[n + 1 - num.size() + i] = num[i] / a0;
  std::vector<double> a(n + 1);
  for (int i = 0; i <= n; ++i) a[i] = tf.den[i] / a0;

  StateSpace ss;
  ss.D = Eigen::MatrixXd::Constant(1, 1, b[0]);
  ss.A = Eigen::MatrixXd::Zero(n, n);
  ss.B = Eigen::MatrixXd::Zero(n, 1);
  ss.C = Eigen::MatrixXd::Zero(1, n);
  // Observable canonical form: x1' = -a1 x1 + x2 + (b1 - a1 b0) u, ...; y = x1 + b0 u.
  for (int i = 0; i < n; ++i) {
    ss.A(i, 0) = -a[i + 1];
    if (i + 1 < n) ss.A(i, i + 1) = 1.0;
    ss.B(i, 0) = b[i + 1] - a[i + 1] * b[0];
  }
  if (n > 0) ss.C(0, 0) = 1.0;
  return ss;
}

ZohDiscretization DiscretizeZoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * dt;
  M.topRightCorner(n, m) = B * dt;
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

FohDiscretization DiscretizeFoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  // z = [x; u; v], u' = v/dt, v' = 0, with v = u[k+1]-u[k].
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 2 * m, n + 2 * m);
  M.block(0, 0, n, n) = A * dt;
  M.block(0, n, n, m) = B * dt;
  M.block(n, n + m, m, m) = Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd E = M.exp();
  return {E.block(0, 0, n, n), E.block(0, n, n, m), E.block(0, n + m, n, m)};
}

std::string ToString(const TransferFunction& tf) {
  std::ostringstream os;
  os.precision(6);
  auto poly = [&](const std::vector<double>& p) {
    os << "[";
    for (size_t i = 0; i < p.size(); ++i) os << (i ? ", " : "") << p[i];
    os << "]";
  };
  os << "num ";
  poly(tf.num);
  os << " / den ";
  poly(tf.den);
  return os.str();
}

}  // namespace cybercue::signal
