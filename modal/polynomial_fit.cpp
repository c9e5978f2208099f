#include "modal/polynomial_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace halewing::modal {
namespace {

// P_k^(j)(s) for k = 0..n, j = 0..r (ds derivatives), by the recurrence differentiated j times:
// (k+1) P_{k+1}^(j) = (2k+1) (s P_k^(j) + j P_k^(j-1)) - k P_{k-1}^(j).
std::vector<std::vector<double>> legendre_table(double s, int n, int r) {
  std::vector<std::vector<double>> P(r + 1, std::vector<double>(n + 1, 0.0));
  for (int j = 0; j <= r; ++j) {
    if (j == 0) P[0][0] = 1;
    if (n >= 1) P[j][1] = j == 0 ? s : (j == 1 ? 1.0 : 0.0);
    for (int k = 1; k < n; ++k)
      P[j][k + 1] = ((2 * k + 1) * (s * P[j][k] + (j > 0 ? j * P[j - 1][k] : 0.0)) - k * P[j][k - 1]) / (k + 1);
  }
  return P;
}

double falling(int a, int b) {  // a (a-1) ... (a-b+1)
  double f = 1;
  for (int i = 0; i < b; ++i) f *= a - i;
  return f;
}

}  // namespace

double LegendreFit::derivative(double x, int r) const {
  const double h = x1 - x0, t = (x - x0) / h, s = 2 * t - 1;
  const int n = int(coef.size()) - 1, q = lowest_power;
  if (n < 0) return 0;
  const auto P = legendre_table(s, n, r);
  // d^r/dt^r [t^q L(s)] = sum_i C(r,i) (d^i t^q/dt^i) (d^(r-i) L/dt^(r-i)), dL/dt = 2 dL/ds.
  double v = 0, binom = 1;
  for (int i = 0; i <= r; ++i) {
    if (i > 0) binom = binom * (r - i + 1) / i;
    if (i > q) break;
    double L = 0;
    for (int k = 0; k <= n; ++k) L += coef[k] * P[r - i][k];
    v += binom * falling(q, i) * std::pow(t, q - i) * std::pow(2.0, r - i) * L;
  }
  return v / std::pow(h, r);
}

std::vector<double> LegendreFit::monomial_coefficients() const {
  const int n = int(coef.size()) - 1, q = lowest_power;
  std::vector<double> a(std::max(0, degree() + 1), 0.0);
  if (n < 0) return a;
  // P_k in powers of t by the recurrence with s = 2t - 1, then shifted by t^q.
  std::vector<std::vector<double>> P(n + 1, std::vector<double>(n + 1, 0.0));
  P[0][0] = 1;
  if (n >= 1) P[1] = std::vector<double>(n + 1, 0.0), P[1][0] = -1, P[1][1] = 2;
  for (int k = 1; k < n; ++k)
    for (int j = 0; j <= k + 1; ++j) {
      const double st = (j > 0 ? 2 * P[k][j - 1] : 0.0) - (j <= k ? P[k][j] : 0.0);  // (2t - 1) P_k
      P[k + 1][j] = ((2 * k + 1) * st - k * (j <= k - 1 ? P[k - 1][j] : 0.0)) / (k + 1);
    }
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= k; ++j) a[q + j] += coef[k] * P[k][j];
  return a;
}

LegendreFit fit_legendre(const std::vector<double>& x, const std::vector<double>& y, int degree, int lowest_power,
                         double x0, double x1) {
  const int m = degree - lowest_power + 1;
  if (x.size() != y.size()) throw std::invalid_argument("polynomial fit: x and y differ in size");
  if (lowest_power < 0 || m < 1) throw std::invalid_argument("polynomial fit: degree below the lowest power");
  if (int(x.size()) < m) throw std::invalid_argument("polynomial fit: need at least as many points as coefficients");
  if (!(x1 > x0)) throw std::invalid_argument("polynomial fit: empty interval");
  LegendreFit f;
  f.x0 = x0;
  f.x1 = x1;
  f.lowest_power = lowest_power;
  const int n = int(x.size());
  Eigen::MatrixXd A(n, m);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double t = (x[i] - x0) / (x1 - x0);
    const auto P = legendre_table(2 * t - 1, m - 1, 0);
    for (int k = 0; k < m; ++k) A(i, k) = std::pow(t, lowest_power) * P[0][k];
    b(i) = y[i];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  f.coef.assign(c.data(), c.data() + m);
  f.rms = std::sqrt((A * c - b).squaredNorm() / n);
  return f;
}

LegendreFit fit_legendre(const std::vector<double>& x, const std::vector<double>& y, int degree, int lowest_power) {
  if (x.empty()) throw std::invalid_argument("polynomial fit: no points");
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return fit_legendre(x, y, degree, lowest_power, *lo, *hi);
}

}  // namespace halewing::modal
