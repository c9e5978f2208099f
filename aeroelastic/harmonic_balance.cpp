// Harmonic balance with AFT; equations in harmonic_balance.hpp.
#include "aeroelastic/harmonic_balance.hpp"

#include <omp.h>

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "aeroelastic/dense_lu.hpp"
#include "modal/blas_threads.hpp"

namespace halewing::aeroelastic {

namespace {
constexpr double kPi = std::numbers::pi;
using cd = std::complex<double>;
}  // namespace

int ParametricSystem::helpers_for(int threads) {
  if (threads <= 1) return 1;
  while (int(helpers_.size()) < threads - 1) {
    std::unique_ptr<ParametricSystem> c = clone();
    if (!c) break;
    helpers_.push_back(std::move(c));
  }
  const int t = std::min(threads, int(helpers_.size()) + 1);
  for (int i = 0; i + 1 < t; ++i)
    if (helpers_[i]->parameter() != parameter()) helpers_[i]->set_parameter(parameter());
  return t;
}

void ParametricSystem::parallel_for(int count, const std::function<void(ParametricSystem&, int)>& body) {
  const int threads = helpers_for(count > 1 && !omp_in_parallel() ? std::min(count, omp_get_max_threads()) : 1);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const int t = omp_get_thread_num();
    ParametricSystem& s = t == 0 ? *this : *helpers_[t - 1];
#pragma omp for schedule(dynamic)
    for (int i = 0; i < count; ++i) body(s, i);
  }
}

void ParametricSystem::jacobian(const double* x, Eigen::MatrixXd& J) {
  const int n = size();
  J.resize(n, n);
  Eigen::VectorXd f0(n), f1(n), xp(n);
  for (int i = 0; i < n; ++i) xp(i) = x[i];
  rhs(x, f0.data());
  for (int c = 0; c < n; ++c) {
    const double h = 1e-7 * std::max(std::abs(x[c]), state_scale(c));
    xp(c) = x[c] + h;
    rhs(xp.data(), f1.data());
    J.col(c) = (f1 - f0) / h;
    xp(c) = x[c];
  }
}

void ParametricSystem::jacobian_product(const double* x, const double* f0, const Eigen::MatrixXd& P,
                                        Eigen::MatrixXd& JP) {
  const int n = size(), k = static_cast<int>(P.cols());
  JP.resize(n, k);
  Eigen::VectorXd xp(n), f1(n), scale(n);
  for (int i = 0; i < n; ++i) scale(i) = std::max(std::abs(x[i]), state_scale(i));
  const Eigen::Map<const Eigen::VectorXd> f0v(f0, n);
  for (int c = 0; c < k; ++c) {
    const double rel = P.col(c).cwiseAbs().cwiseQuotient(scale).maxCoeff();
    if (!(rel > 0)) {
      JP.col(c).setZero();
      continue;
    }
    const double h = 1e-7 / rel;
    for (int i = 0; i < n; ++i) xp(i) = x[i] + h * P(i, c);
    rhs(xp.data(), f1.data());
    JP.col(c) = (f1 - f0v) / h;
  }
}

void HbSettings::validate() const {
  if (harmonics < 1 || harmonics > kMaxHarmonics)
    throw std::invalid_argument("harmonic balance: harmonics must be in 1.." + std::to_string(kMaxHarmonics) +
                                " (got " + std::to_string(harmonics) + ")");
  if (time_samples != 0 && time_samples < 2 * harmonics + 1)
    throw std::invalid_argument("harmonic balance: time_samples must be 0 (automatic) or at least 2 N + 1");
  if (!(parameter_step > 0)) throw std::invalid_argument("harmonic balance: parameter_step must be > 0");
}

HarmonicBalance::HarmonicBalance(ParametricSystem& s, const HbSettings& st) : sys_(s), set_(st) {
  set_.validate();
  n_ = s.size();
  N_ = st.harmonics;
  if (st.time_samples > 0) {
    M_ = st.time_samples;
  } else {
    int p = 1;
    while (p < 4 * N_ + 4) p *= 2;
    M_ = std::max(128, p);
  }
  xs_.resize(M_, n_);
  fs_.resize(M_, n_);
}

void HarmonicBalance::synthesise(const Eigen::VectorXd& X) {
  if (X.size() != unknowns()) throw std::invalid_argument("harmonic balance: wrong coefficient vector size");
  // x_m = sum_k C_k e^{i k theta_m}, C_0 = a_0, C_k = (a_k - i b_k)/2, C_{M-k} = conj(C_k):
  // evaluated as M times Eigen's (1/M-scaled) inverse FFT.
  Eigen::FFT<double> fft;
  std::vector<cd> C(M_), x(M_);
  for (int i = 0; i < n_; ++i) {
    std::fill(C.begin(), C.end(), cd(0, 0));
    C[0] = X(i);
    for (int k = 1; k <= N_; ++k) {
      const cd c(0.5 * X(cos_index(k, i)), -0.5 * X(sin_index(k, i)));
      C[k % M_] += c;
      C[(M_ - k) % M_] += std::conj(c);
    }
    fft.inv(x, C);
    for (int m = 0; m < M_; ++m) xs_(m, i) = M_ * x[m].real();
  }
}

Eigen::MatrixXd HarmonicBalance::time_samples(const Eigen::VectorXd& X) const {
  auto* self = const_cast<HarmonicBalance*>(this);
  self->synthesise(X);
  return xs_;
}

Eigen::VectorXd HarmonicBalance::state_at(const Eigen::VectorXd& X, double theta) const {
  Eigen::VectorXd x = X.head(n_);
  for (int k = 1; k <= N_; ++k)
    x += std::cos(k * theta) * X.segment(cos_index(k, 0), n_) + std::sin(k * theta) * X.segment(sin_index(k, 0), n_);
  return x;
}

void HarmonicBalance::residual(const Eigen::VectorXd& X, double omega, Eigen::VectorXd& R) {
  synthesise(X);
  // The samples are independent: spread over the threads (each on its own copy of the system).
  sys_.parallel_for(M_, [&](ParametricSystem& s, int m) {
    thread_local Eigen::VectorXd xm, f;  // per-thread scratch: no allocation per sample
    xm = xs_.row(m).transpose();
    f.resize(n_);
    s.rhs(xm.data(), f.data());
    fs_.row(m) = f.transpose();
  });
  Eigen::FFT<double> fft;
  std::vector<cd> in(M_), out(M_);
  R.resize(unknowns());
  for (int i = 0; i < n_; ++i) {
    for (int m = 0; m < M_; ++m) in[m] = cd(fs_(m, i), 0.0);
    fft.fwd(out, in);
    R(i) = -out[0].real() / M_;
    for (int k = 1; k <= N_; ++k) {
      const cd F = out[k % M_] / double(M_);
      const double Fc = 2 * F.real(), Fs = -2 * F.imag();
      R(cos_index(k, i)) = k * omega * X(sin_index(k, i)) - Fc;
      R(sin_index(k, i)) = -k * omega * X(cos_index(k, i)) - Fs;
    }
  }
}

void HarmonicBalance::jacobian(const Eigen::VectorXd& X, double omega, Eigen::MatrixXd& JX, Eigen::VectorXd& dRdw,
                               Eigen::VectorXd* dRdU) {
  const int n = n_, m_count = M_;
  synthesise(X);
  // df/dx at every sample, then the DFT of every entry.
  std::vector<Eigen::MatrixXd> A(m_count);
  sys_.parallel_for(m_count, [&](ParametricSystem& s, int m) {
    thread_local Eigen::VectorXd xm;
    xm = xs_.row(m).transpose();
    s.jacobian(xm.data(), A[m]);
  });
  Aj_re_.assign(m_count, Eigen::MatrixXd::Zero(n, n));
  Aj_im_.assign(m_count, Eigen::MatrixXd::Zero(n, n));
#pragma omp parallel for schedule(static) if (n >= 16)
  for (int r = 0; r < n; ++r) {
    Eigen::FFT<double> fft;
    std::vector<cd> in(m_count), out(m_count);
    for (int c = 0; c < n; ++c) {
      bool any = false;
      for (int m = 0; m < m_count; ++m) {
        in[m] = cd(A[m](r, c), 0.0);
        any = any || A[m](r, c) != 0.0;
      }
      if (!any) continue;
      fft.fwd(out, in);
      for (int j = 0; j < m_count; ++j) {
        Aj_re_[j](r, c) = out[j].real() / m_count;
        Aj_im_[j](r, c) = out[j].imag() / m_count;
      }
    }
  }
  auto mod = [m_count](int j) { return ((j % m_count) + m_count) % m_count; };
  const int U = unknowns();
  JX.setZero(U, U);
  // Complex response coefficient G at harmonic k to a unit perturbation pattern: rows of the real
  // residual get -Re G (k = 0), -2 Re G (cos), +2 Im G (sin) (R = D X - F).
  auto put = [&](int k, int col0, const Eigen::MatrixXd& Gre, const Eigen::MatrixXd& Gim) {
    if (k == 0) {
      JX.block(0, col0, n, n) -= Gre;
    } else {
      JX.block(cos_index(k, 0), col0, n, n) -= 2.0 * Gre;
      JX.block(sin_index(k, 0), col0, n, n) += 2.0 * Gim;
    }
  };
  for (int k = 0; k <= N_; ++k) {
    // l = 0: G = A^_k.
    put(k, 0, Aj_re_[mod(k)], Aj_im_[mod(k)]);
    for (int l = 1; l <= N_; ++l) {
      const int jm = mod(k - l), jp = mod(k + l);
      // cos: (A^_{k-l} + A^_{k+l}) / 2
      put(k, cos_index(l, 0), 0.5 * (Aj_re_[jm] + Aj_re_[jp]), 0.5 * (Aj_im_[jm] + Aj_im_[jp]));
      // sin: -i (A^_{k-l} - A^_{k+l}) / 2 = (Im D - i Re D)/2 with D = A^_{k-l} - A^_{k+l}
      put(k, sin_index(l, 0), 0.5 * (Aj_im_[jm] - Aj_im_[jp]), -0.5 * (Aj_re_[jm] - Aj_re_[jp]));
    }
  }
  // The derivative term D(omega).
  dRdw.setZero(U);
  for (int k = 1; k <= N_; ++k)
    for (int i = 0; i < n; ++i) {
      JX(cos_index(k, i), sin_index(k, i)) += k * omega;
      JX(sin_index(k, i), cos_index(k, i)) -= k * omega;
      dRdw(cos_index(k, i)) = k * X(sin_index(k, i));
      dRdw(sin_index(k, i)) = -k * X(cos_index(k, i));
    }
  if (dRdU) {
    const double U0 = sys_.parameter();
    const double h = set_.parameter_step * std::max(1.0, std::abs(U0));
    Eigen::VectorXd R0, R1;
    residual(X, omega, R0);
    sys_.set_parameter(U0 + h);
    residual(X, omega, R1);
    sys_.set_parameter(U0);
    *dRdU = (R1 - R0) / h;
  }
}

double HarmonicBalance::output_mean(const Eigen::VectorXd& X, const Eigen::VectorXd& c) const {
  return c.dot(X.head(n_));
}

double HarmonicBalance::output_harmonic(const Eigen::VectorXd& X, const Eigen::VectorXd& c, int k) const {
  if (k == 0) return std::abs(output_mean(X, c));
  const double a = c.dot(X.segment(cos_index(k, 0), n_)), b = c.dot(X.segment(sin_index(k, 0), n_));
  return std::hypot(a, b);
}

double HarmonicBalance::output_rms(const Eigen::VectorXd& X, const Eigen::VectorXd& c) const {
  double s = 0;
  for (int k = 1; k <= N_; ++k) {
    const double A = output_harmonic(X, c, k);
    s += 0.5 * A * A;
  }
  return std::sqrt(s);
}

double HarmonicBalance::output_peak(const Eigen::VectorXd& X, const Eigen::VectorXd& c) const {
  const double mean = output_mean(X, c);
  double mx = 0;
  const int S = 4 * M_;
  for (int s = 0; s < S; ++s) mx = std::max(mx, std::abs(c.dot(state_at(X, 2 * kPi * s / S)) - mean));
  return mx;
}

Eigen::VectorXd HarmonicBalance::resize_coefficients(const Eigen::VectorXd& X, int from) const {
  Eigen::VectorXd Y = Eigen::VectorXd::Zero(unknowns());
  Y.head(n_) = X.head(n_);
  for (int k = 1; k <= std::min(from, N_); ++k) {
    Y.segment(cos_index(k, 0), n_) = X.segment(n_ * (2 * k - 1), n_);
    Y.segment(sin_index(k, 0), n_) = X.segment(n_ * 2 * k, n_);
  }
  return Y;
}

HbNewtonResult solve_fixed_parameter(HarmonicBalance& hb, Eigen::VectorXd& X, double& omega, int phase_state,
                                     int max_iterations, double tol) {
  const modal::ScopedBlasThreads one_blas_thread(1);  // the dgetrf of DenseLU (see ScopedBlasThreads)
  HbNewtonResult res;
  const int U = hb.unknowns();
  Eigen::MatrixXd JX, J(U + 1, U + 1);
  Eigen::VectorXd R, dRdw, rhs(U + 1);
  for (int it = 1; it <= max_iterations; ++it) {
    hb.residual(X, omega, R);
    if (!R.allFinite()) return res;
    hb.jacobian(X, omega, JX, dRdw);
    J.setZero();
    J.topLeftCorner(U, U) = JX;
    J.topRightCorner(U, 1) = dRdw;
    J(U, hb.sin_index(1, phase_state)) = 1.0;
    rhs.head(U) = -R;
    rhs(U) = -X(hb.sin_index(1, phase_state));
    const Eigen::VectorXd dz = DenseLU(J).solve(rhs);
    if (!dz.allFinite()) return res;
    X += dz.head(U);
    omega += dz(U);
    res.iterations = it;
    if (dz.norm() <= tol * (1.0 + X.norm() + std::abs(omega))) {
      hb.residual(X, omega, R);
      res.residual_norm = R.norm();
      res.converged = R.allFinite();
      return res;
    }
  }
  hb.residual(X, omega, R);
  res.residual_norm = R.norm();
  return res;
}

HillResult hill_stability(const Eigen::MatrixXd& JX, int n) {
  HillResult h;
  Eigen::EigenSolver<Eigen::MatrixXd> es(-JX, false);
  if (es.info() != Eigen::Success) throw std::runtime_error("hill_stability: eigenvalue solver failed");
  std::vector<cd> ev(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
  std::stable_sort(ev.begin(), ev.end(),
                   [](const cd& a, const cd& b) { return std::abs(a.imag()) < std::abs(b.imag()); });
  ev.resize(std::min<size_t>(n, ev.size()));
  std::sort(ev.begin(), ev.end(), [](const cd& a, const cd& b) { return a.real() > b.real(); });
  h.exponents.resize(ev.size());
  double best = INFINITY;
  for (size_t i = 0; i < ev.size(); ++i) {
    h.exponents(i) = ev[i];
    if (std::abs(ev[i]) < best) {
      best = std::abs(ev[i]);
      h.trivial = static_cast<int>(i);
    }
  }
  h.max_real = -INFINITY;
  for (int i = 0; i < h.exponents.size(); ++i)
    if (i != h.trivial) h.max_real = std::max(h.max_real, h.exponents(i).real());
  h.stable = h.max_real < 0;
  return h;
}

}  // namespace halewing::aeroelastic
