#include "cybercue/ident/channel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace cybercue::ident {
namespace {

// Maps the four stencil values to the coefficients c_j of p(s) = sum c_j s^j,
// s in [0, 1] across the interval, for nodes at the given offsets.
Eigen::Matrix4d LagrangeToMonomial(const std::array<double, 4>& offsets) {
  Eigen::Matrix4d V;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) V(i, j) = std::pow(offsets[static_cast<size_t>(i)], j);
  return V.inverse();
}

// Lagrange weights at s for nodes at the given offsets.
std::array<double, 4> LagrangeWeights(const std::array<double, 4>& o, double s) {
  std::array<double, 4> w{};
  for (size_t i = 0; i < 4; ++i) {
    double v = 1.0;
    for (size_t j = 0; j < 4; ++j)
      if (j != i) v *= (s - o[j]) / (o[i] - o[j]);
    w[i] = v;
  }
  return w;
}

constexpr std::array<double, 4> kStart{0.0, 1.0, 2.0, 3.0};
constexpr std::array<double, 4> kInterior{-1.0, 0.0, 1.0, 2.0};
constexpr std::array<double, 4> kEnd{-2.0, -1.0, 0.0, 1.0};

}  // namespace

CubicHoldDiscretization DiscretizeCubicHold(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, double dt) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 4, n + 4);
  M.topLeftCorner(n, n) = A * dt;
  M.block(0, n, n, 1) = B * dt;
  for (int j = 0; j < 3; ++j) M(n + j, n + j + 1) = 1.0;
  const Eigen::MatrixXd E = M.exp();
  Eigen::MatrixXd Gamma(n, 4);
  const double fact[4] = {1.0, 1.0, 2.0, 6.0};
  for (int j = 0; j < 4; ++j) Gamma.col(j) = E.block(0, n + j, n, 1) * fact[j];
  CubicHoldDiscretization d;
  d.Phi = E.topLeftCorner(n, n);
  static const Eigen::Matrix4d Ls = LagrangeToMonomial(kStart);
  static const Eigen::Matrix4d Li = LagrangeToMonomial(kInterior);
  static const Eigen::Matrix4d Le = LagrangeToMonomial(kEnd);
  d.W[0] = Gamma * Ls;
  d.W[1] = Gamma * Li;
  d.W[2] = Gamma * Le;
  return d;
}

std::vector<double> FilterCubicHold(const signal::TransferFunction& tf, double dt, const std::vector<double>& x) {
  const auto ss = signal::Realize(tf);
  const size_t n = x.size();
  std::vector<double> y(n, 0.0);
  const double D = ss.D(0, 0);
  if (ss.order() == 0) {
    for (size_t k = 0; k < n; ++k) y[k] = D * x[k];
    return y;
  }
  if (n < 4) throw std::invalid_argument("FilterCubicHold needs at least 4 samples");
  const auto d = DiscretizeCubicHold(ss.A, ss.B.col(0), dt);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(ss.order());
  const Eigen::RowVectorXd C = ss.C.row(0);
  for (size_t k = 0; k < n; ++k) {
    y[k] = C.dot(s) + D * x[k];
    if (k + 1 == n) break;
    Eigen::Vector4d st;
    int which;
    if (k == 0) {
      which = 0;
      st << x[0], x[1], x[2], x[3];
    } else if (k + 2 <= n - 1) {
      which = 1;
      st << x[k - 1], x[k], x[k + 1], x[k + 2];
    } else {
      which = 2;
      st << x[k - 2], x[k - 1], x[k], x[k + 1];
    }
    s = d.Phi * s + d.W[static_cast<size_t>(which)] * st;
  }
  return y;
}

void DelaySamples(const double* z, size_t n, double tau, double dt, size_t begin, size_t end, double* out) {
  if (!(tau >= 0.0) || !std::isfinite(tau)) throw std::invalid_argument("delay must be >= 0");
  const double r = tau / dt;
  const long m = static_cast<long>(std::floor(r));
  double f = r - static_cast<double>(m);  // position k - r = (k - m - 1) + (1 - f)
  long shift;                             // base node i = k - shift, s in [0, 1)
  double s;
  if (f < 1e-12) {
    shift = m;
    s = 0.0;
  } else {
    shift = m + 1;
    s = 1.0 - f;
  }
  const auto wi = LagrangeWeights(kInterior, s);
  const auto we = LagrangeWeights(kEnd, s);
  const long N = static_cast<long>(n);
  auto at = [&](long j) { return (j < 0) ? 0.0 : z[static_cast<size_t>(j)]; };
  // Fast path: the whole stencil inside the record.
  size_t k = begin;
  if (s == 0.0) {
    for (; k < end && static_cast<long>(k) - shift < 0; ++k) out[k - begin] = 0.0;
    for (; k < end; ++k) out[k - begin] = z[static_cast<size_t>(static_cast<long>(k) - shift)];
    return;
  }
  for (; k < end && static_cast<long>(k) - shift - 1 < 0; ++k) {
    const long i = static_cast<long>(k) - shift;
    out[k - begin] = wi[0] * at(i - 1) + wi[1] * at(i) + wi[2] * at(i + 1) + wi[3] * at(i + 2);
  }
  {
    const double w0 = wi[0], w1 = wi[1], w2 = wi[2], w3 = wi[3];
    const long last = N - 3 + shift;  // k <= last keeps i + 2 <= N - 1
    const size_t kend = std::min(end, static_cast<size_t>(std::max(last + 1, 0L)));
    for (; k < kend; ++k) {
      const double* zz = z + (static_cast<long>(k) - shift - 1);
      out[k - begin] = w0 * zz[0] + w1 * zz[1] + w2 * zz[2] + w3 * zz[3];
    }
  }
  for (; k < end; ++k) {
    const long i = static_cast<long>(k) - shift;
    if (s == 0.0) {
      out[k - begin] = at(i);
    } else if (i + 2 <= N - 1) {
      out[k - begin] = wi[0] * at(i - 1) + wi[1] * at(i) + wi[2] * at(i + 1) + wi[3] * at(i + 2);
    } else {
      out[k - begin] = we[0] * at(i - 2) + we[1] * at(i - 1) + we[2] * at(i) + we[3] * at(i + 1);
    }
  }
}

std::vector<double> DelaySamples(const std::vector<double>& z, double tau, double dt) {
  std::vector<double> out(z.size());
  DelaySamples(z.data(), z.size(), tau, dt, 0, z.size(), out.data());
  return out;
}

std::vector<double> SimulateChannel(const signal::TransferFunction& tf, double tau, double dt,
                                    const std::vector<double>& x) {
  return DelaySamples(FilterCubicHold(tf, dt, x), tau, dt);
}

}  // namespace cybercue::ident
