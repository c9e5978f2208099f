// Hopf point, pseudo-arclength continuation of HB limit cycles, folds; equations in continuation.hpp.
#include "aeroelastic/continuation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <stdexcept>

#include "aeroelastic/dense_lu.hpp"
#include "aeroelastic/floquet.hpp"
#include "modal/blas_threads.hpp"

namespace halewing::aeroelastic {

namespace {
constexpr double kPi = std::numbers::pi;
}

void ContinuationSettings::validate() const {
  if (!(parameter_max > parameter_min))
    throw std::invalid_argument("continuation: parameter_max must exceed parameter_min");
  if (!(amplitude_reference > 0)) throw std::invalid_argument("continuation: amplitude_reference must be > 0");
  if (!(parameter_reference >= 0)) throw std::invalid_argument("continuation: parameter_reference must be >= 0");
  if (!(start_amplitude > 0)) throw std::invalid_argument("continuation: start_amplitude must be > 0");
  if (!(ds_min > 0) || !(ds_min <= ds_initial) || !(ds_initial <= ds_max))
    throw std::invalid_argument("continuation: need 0 < ds_min <= ds_initial <= ds_max");
  if (!(max_turn_deg > 0 && max_turn_deg < 90))
    throw std::invalid_argument("continuation: max_turn_deg must be in (0, 90)");
  if (max_points < 3) throw std::invalid_argument("continuation: max_points must be >= 3");
  if (newton_max < 2 || newton_fast < 1 || newton_fast >= newton_max)
    throw std::invalid_argument("continuation: need 1 <= newton_fast < newton_max");
  if (!(newton_tolerance > 0)) throw std::invalid_argument("continuation: newton_tolerance must be > 0");
  if (floquet_steps < 8) throw std::invalid_argument("continuation: floquet_steps must be >= 8");
  if (!(floquet_tolerance >= 0)) throw std::invalid_argument("continuation: floquet_tolerance must be >= 0");
  if (floquet_tolerance > 0 && floquet_max_steps < floquet_steps)
    throw std::invalid_argument("continuation: floquet_max_steps must be >= floquet_steps");
}

bool solve_equilibrium(ParametricSystem& sys, Eigen::VectorXd& x, int max_iterations, double tol) {
  const int n = sys.size();
  if (x.size() != n) x = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd f(n);
  Eigen::MatrixXd J;
  for (int it = 0; it < max_iterations; ++it) {
    sys.rhs(x.data(), f.data());
    if (!f.allFinite()) return false;
    sys.jacobian(x.data(), J);
    const Eigen::VectorXd dx = J.partialPivLu().solve(-f);
    if (!dx.allFinite()) return false;
    x += dx;
    if (dx.norm() <= tol * std::max(1.0, x.norm())) return true;
  }
  sys.rhs(x.data(), f.data());
  return f.norm() < 1e-8;
}

namespace {
struct Spectrum {
  double growth = -INFINITY;  // rightmost real part among oscillatory roots
  std::complex<double> lambda;
  Eigen::VectorXcd v;
};
Spectrum rightmost_pair(ParametricSystem& sys, const Eigen::VectorXd& xe, bool vectors) {
  Eigen::MatrixXd J;
  sys.jacobian(xe.data(), J);
  Eigen::EigenSolver<Eigen::MatrixXd> es(J, vectors);
  Spectrum s;
  int best = -1;
  for (int i = 0; i < es.eigenvalues().size(); ++i) {
    const auto l = es.eigenvalues()(i);
    if (l.imag() <= 1e-9 * std::max(1.0, std::abs(l))) continue;
    if (l.real() > s.growth) {
      s.growth = l.real();
      s.lambda = l;
      best = i;
    }
  }
  if (vectors && best >= 0) s.v = es.eigenvectors().col(best);
  return s;
}
}  // namespace

HopfPoint locate_hopf(ParametricSystem& sys, const std::vector<double>& scan, const Eigen::VectorXd& guess,
                      double tol) {
  HopfPoint h;
  if (scan.size() < 2) {
    h.reason = "fewer than two scan speeds";
    return h;
  }
  Eigen::VectorXd x = guess;
  double U0 = scan[0], g0 = 0;
  Eigen::VectorXd x0;
  for (size_t k = 0; k < scan.size(); ++k) {
    sys.set_parameter(scan[k]);
    if (!solve_equilibrium(sys, x)) {
      h.reason = "no equilibrium at U = " + std::to_string(scan[k]);
      return h;
    }
    const double g = rightmost_pair(sys, x, false).growth;
    if (k > 0 && g0 < 0 && g >= 0) {
      // Bisection on the growth rate between U0 (stable) and scan[k] (unstable).
      double lo = U0, hi = scan[k];
      Eigen::VectorXd xl = x0;
      while (hi - lo > tol * std::max(1.0, hi)) {
        const double mid = 0.5 * (lo + hi);
        Eigen::VectorXd xm = xl;
        sys.set_parameter(mid);
        if (!solve_equilibrium(sys, xm)) {
          h.reason = "no equilibrium near the Hopf point";
          return h;
        }
        if (rightmost_pair(sys, xm, false).growth < 0) {
          lo = mid;
          xl = xm;
        } else {
          hi = mid;
        }
      }
      const double UH = 0.5 * (lo + hi);
      sys.set_parameter(UH);
      Eigen::VectorXd xe = xl;
      solve_equilibrium(sys, xe);
      const Spectrum s = rightmost_pair(sys, xe, true);
      h.found = true;
      h.parameter = UH;
      h.omega = s.lambda.imag();
      h.equilibrium = xe;
      Eigen::VectorXcd v = s.v;
      int p = 0;
      v.cwiseAbs().maxCoeff(&p);
      v *= std::conj(v(p)) / std::abs(v(p));  // v_p real positive
      v /= v.norm();
      h.eigenvector = v;
      h.phase_state = p;
      return h;
    }
    U0 = scan[k];
    g0 = g;
    x0 = x;
  }
  h.reason = "no crossing of an oscillatory root between " + std::to_string(scan.front()) + " and " +
             std::to_string(scan.back());
  return h;
}

// On `sys`: hb's own system, or a copy of it (Floquet only: Hill's method uses hb's Jacobian).
void assess_stability(HarmonicBalance& hb, ParametricSystem& sys, BranchPoint& p, StabilityMethod method, int steps,
                      double tolerance, int max_steps) {
  if (method == StabilityMethod::None) return;
  const double U0 = sys.parameter();
  sys.set_parameter(p.parameter);
  bool have_f = false;
  if (method == StabilityMethod::Floquet || method == StabilityMethod::Both) {
    const Eigen::VectorXd x0 = hb.state_at(p.X, 0.0);
    const double T = 2 * kPi / p.omega;
    FloquetResult f = floquet_multipliers(sys, x0, T, steps);
    int used = steps;
    p.floquet_steps_total = steps;
    // RK4 error O(h^4) where f is smooth, about O(h^2) across a kink (stall onset): each doubling
    // divides the trivial multiplier's error by 3..16 until it is below the tolerance.
    while (tolerance > 0 && f.trivial_error > tolerance && 2 * used <= max_steps) {
      used *= 2;
      f = floquet_multipliers(sys, x0, T, used);
      p.floquet_steps_total += used;
    }
    p.floquet_max_modulus = f.max_modulus;
    p.floquet_trivial_error = f.trivial_error;
    p.floquet_stable = f.stable;
    p.floquet_steps = used;
    p.floquet_reliable = !(tolerance > 0) || f.trivial_error <= tolerance;
    have_f = true;
  }
  if (method == StabilityMethod::Hill || method == StabilityMethod::Both) {
    Eigen::MatrixXd JX;
    Eigen::VectorXd dw;
    hb.jacobian(p.X, p.omega, JX, dw);
    const HillResult h = hill_stability(JX, hb.states());
    p.hill_max_real = h.max_real;
    p.hill_stable = h.stable;
  }
  p.stability_known = true;
  p.stable = have_f ? p.floquet_stable : p.hill_stable;
  sys.set_parameter(U0);
}

void assess_stability(HarmonicBalance& hb, BranchPoint& p, StabilityMethod method, int steps, double tolerance,
                      int max_steps) {
  assess_stability(hb, hb.system(), p, method, steps, tolerance, max_steps);
}

namespace {

// The continuation state: scaled unknowns and the HB object.
class Tracer {
 public:
  Tracer(HarmonicBalance& hb, const HopfPoint& hopf, const ContinuationSettings& st) : hb_(hb), st_(st) {
    m_ = hb.unknowns();
    n_ = hb.states();
    p_ = hopf.phase_state;
    c_ = st.output.size() == n_ ? st.output : Eigen::VectorXd::Unit(n_, 0);
    const Eigen::VectorXcd& v = hopf.eigenvector;
    const double cv = std::abs(c_.cast<std::complex<double>>().dot(v));  // |c . v| (c real)
    eps_ref_ = st.amplitude_reference / std::max(cv, 1e-300);
    const double vmax = v.cwiseAbs().maxCoeff();
    S_.resize(m_ + 2);
    W_ = Eigen::VectorXd::Ones(m_ + 2);
    for (int b = 0; b < 2 * hb.harmonics() + 1; ++b)
      for (int i = 0; i < n_; ++i) {
        S_(b * n_ + i) = eps_ref_ * std::max(std::abs(v(i)), 1e-3 * vmax);
        // States that do not move at the Hopf point (e.g. the stall states, zero below stall) have
        // no natural scale: they are left out of the arclength norm (weight 0), or once they wake
        // up they dominate it and the tangent turns onto them.
        if (std::abs(v(i)) < 1e-2 * vmax) W_(b * n_ + i) = 0.0;
      }
    S_(m_) = 0.01 * std::abs(hopf.omega);
    S_(m_ + 1) = st.parameter_reference > 0 ? st.parameter_reference : 0.01 * hopf.parameter;
  }
  // Weighted inner product of the arclength norm.
  double wdot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const { return (a.cwiseProduct(W_)).dot(b); }
  Eigen::VectorXd weighted(const Eigen::VectorXd& a) const { return a.cwiseProduct(W_); }
  int size() const { return m_ + 2; }
  Eigen::VectorXd pack(const Eigen::VectorXd& X, double w, double U) const {
    Eigen::VectorXd z(m_ + 2);
    z.head(m_) = X;
    z(m_) = w;
    z(m_ + 1) = U;
    return z.cwiseQuotient(S_);
  }
  Eigen::VectorXd X(const Eigen::VectorXd& zh) const { return zh.head(m_).cwiseProduct(S_.head(m_)); }
  double omega(const Eigen::VectorXd& zh) const { return zh(m_) * S_(m_); }
  double U(const Eigen::VectorXd& zh) const { return zh(m_ + 1) * S_(m_ + 1); }
  // Residual (m + 1: HB and phase) at zh.
  void residual(const Eigen::VectorXd& zh, Eigen::VectorXd& F) {
    hb_.system().set_parameter(U(zh));
    Eigen::VectorXd R;
    hb_.residual(X(zh), omega(zh), R);
    ++residuals;
    F.resize(m_ + 1);
    F.head(m_) = R;
    F(m_) = zh(hb_.sin_index(1, p_));
  }
  // Jacobian (m + 1) x (m + 2) w.r.t. zh.
  // The matrices (a few hundred rows) live in members: fresh ones per call cost an mmap, page
  // faults and a memset each (about a fifth of the tracing time in a profile of the wing).
  void jacobian(const Eigen::VectorXd& zh, Eigen::MatrixXd& J) {
    hb_.system().set_parameter(U(zh));
    hb_.jacobian(X(zh), omega(zh), JX_, dw_, &dU_);
    ++jacobians;
    J.resize(m_ + 1, m_ + 2);
    J.topLeftCorner(m_, m_).noalias() = JX_ * S_.head(m_).asDiagonal();
    J.col(m_).head(m_) = dw_ * S_(m_);
    J.col(m_ + 1).head(m_) = dU_ * S_(m_ + 1);
    J.row(m_).setZero();
    J(m_, hb_.sin_index(1, p_)) = 1.0;
  }
  // Unit tangent at zh oriented along `prev`.
  Eigen::VectorXd tangent(const Eigen::MatrixXd& J, const Eigen::VectorXd& prev) {
    At_.resize(m_ + 2, m_ + 2);
    At_.topRows(m_ + 1) = J;
    At_.row(m_ + 1) = weighted(prev).transpose();
    Eigen::VectorXd r = Eigen::VectorXd::Zero(m_ + 2);
    r(m_ + 1) = 1.0;
    lut_.compute(At_);
    Eigen::VectorXd t = lut_.solve(r);
    t /= std::sqrt(wdot(t, t));
    if (wdot(t, prev) < 0) t = -t;
    return t;
  }
  // Corrector: extra equation row `extra` . zh = extra_value (arclength hyperplane or amplitude).
  // J0: a Jacobian to start the chord iterations with (the previous point's), else computed at zh.
  // tangent_out: the unit tangent from the last factorisation, [J; extra] t = e_last (for an
  // arclength corrector, extra = W t_k: the tangent system of the chord Jacobian, oriented along t_k).
  bool correct(Eigen::VectorXd& zh, const Eigen::VectorXd& extra, double extra_value, int& iterations,
               Eigen::MatrixXd* Jout = nullptr, const Eigen::MatrixXd* J0 = nullptr,
               Eigen::VectorXd* tangent_out = nullptr) {
    Eigen::MatrixXd& J = Jc_;
    Eigen::MatrixXd& A = Ac_;
    DenseLU& lu = luc_;
    if (J0)
      J = *J0;
    else
      jacobian(zh, J);
    A.resize(m_ + 2, m_ + 2);
    A.topRows(m_ + 1) = J;
    A.row(m_ + 1) = extra.transpose();
    lu.compute(A);
    Eigen::VectorXd F, r(m_ + 2);
    double last = INFINITY;
    int since_refresh = 0;
    for (int it = 1; it <= st_.newton_max; ++it) {
      residual(zh, F);
      if (!F.allFinite()) return false;
      r.head(m_ + 1) = -F;
      r(m_ + 1) = extra_value - extra.dot(zh);
      const Eigen::VectorXd dz = lu.solve(r);
      if (!dz.allFinite()) return false;
      zh += dz;
      iterations = it;
      const double nd = dz.norm();
      if (nd <= st_.newton_tolerance * (1.0 + zh.norm())) {
        if (Jout) jacobian(zh, *Jout);
        if (tangent_out) {
          r.setZero();
          r(m_ + 1) = 1.0;
          *tangent_out = lu.solve(r);
          *tangent_out /= std::sqrt(wdot(*tangent_out, *tangent_out));
          if (!tangent_out->allFinite()) return false;
        }
        return true;
      }
      // Chord iterations contract linearly; refresh the Jacobian when they slow down.
      ++since_refresh;
      if (nd > 0.3 * last && since_refresh >= 2) {
        jacobian(zh, J);
        A.topRows(m_ + 1) = J;
        lu.compute(A);
        since_refresh = 0;
      }
      if (nd > 1e3 * std::max(1.0, last == INFINITY ? 1.0 : last)) return false;
      last = nd;
    }
    return false;
  }
  Eigen::VectorXd unit(int i) const { return Eigen::VectorXd::Unit(m_ + 2, i); }
  int phase() const { return p_; }
  double eps_ref() const { return eps_ref_; }
  const Eigen::VectorXd& output() const { return c_; }
  int jacobians = 0, residuals = 0;

 private:
  HarmonicBalance& hb_;
  const ContinuationSettings& st_;
  int m_ = 0, n_ = 0, p_ = 0;
  Eigen::VectorXd S_, W_, c_;
  double eps_ref_ = 1.0;
  Eigen::MatrixXd JX_, Jc_, Ac_, At_;
  Eigen::VectorXd dw_, dU_;
  DenseLU luc_, lut_;
};

}  // namespace

Branch continue_limit_cycles(HarmonicBalance& hb, const HopfPoint& hopf, const ContinuationSettings& st) {
  st.validate();
  const modal::ScopedBlasThreads one_blas_thread(1);  // the dgetrf of DenseLU (see ScopedBlasThreads)
  // The matrices here are a few hundred rows: Eigen's OpenMP-parallel products and LU only lose
  // on a shared machine (measured: LU of 464 x 464 0.32 s with the default threads at load 5,
  // 0.006-0.014 s with one), so one thread while tracing, the caller's setting restored after.
  struct OneThread {
    int saved = Eigen::nbThreads();
    OneThread() { Eigen::setNbThreads(1); }
    ~OneThread() { Eigen::setNbThreads(saved); }
  } one_thread;
  const auto t0 = std::chrono::steady_clock::now();
  Branch br;
  br.hopf = hopf;
  br.harmonics = hb.harmonics();
  if (!hopf.found) {
    br.end_reason = "no Hopf point: " + hopf.reason;
    return br;
  }
  const int n = hb.states();
  if (hopf.equilibrium.size() != n || hopf.eigenvector.size() != n)
    throw std::invalid_argument("continuation: Hopf point and system sizes differ");
  Tracer tr(hb, hopf, st);
  const int m = hb.unknowns(), iw = m, iU = m + 1;
  const int ia = hb.cos_index(1, tr.phase());
  ParametricSystem& sys = hb.system();

  // Floquet stability of every cycle after the branch is traced, the cycles spread over the threads
  // by ParametricSystem::parallel_for (each thread on its own copy of the system: the same numbers
  // as one after the other). Hill's method needs hb's Jacobian and stays in the loop.
  const bool defer_stability = st.stability == StabilityMethod::Floquet;
  auto make_point = [&](const Eigen::VectorXd& zh, const Eigen::VectorXd& t, int its) {
    BranchPoint p;
    p.X = tr.X(zh);
    p.omega = tr.omega(zh);
    p.parameter = tr.U(zh);
    p.output_rms = hb.output_rms(p.X, tr.output());
    p.output_mean = hb.output_mean(p.X, tr.output());
    p.output_first_harmonic = hb.output_harmonic(p.X, tr.output(), 1);
    p.output_peak = hb.output_peak(p.X, tr.output());
    p.tangent_parameter = t(iU);
    p.newton_iterations = its;
    if (!defer_stability) {
      const auto ts0 = std::chrono::steady_clock::now();
      assess_stability(hb, sys, p, st.stability, st.floquet_steps, st.floquet_tolerance, st.floquet_max_steps);
      br.stability_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - ts0).count();
      if ((st.stability == StabilityMethod::Floquet || st.stability == StabilityMethod::Both) && !p.floquet_reliable)
        ++br.floquet_unreliable;
      br.floquet_steps_total += p.floquet_steps_total;
    }
    return p;
  };
  auto say = [&](const BranchPoint& p, const char* tag) {
    if (!st.progress) return;
    char line[256];
    std::snprintf(line, sizeof line, "hb N=%d %-5s U = %9.5f  rms %11.5g  f %9.5g  %s%s", hb.harmonics(), tag,
                  p.parameter, p.output_rms, p.omega / (2 * kPi),
                  p.stability_known ? (p.stable ? "stable" : "unstable") : "", p.fold ? "  FOLD" : "");
    st.progress(line);
  };

  // Start: two points with the amplitude of a_1[p] fixed.
  Eigen::VectorXd X0 = Eigen::VectorXd::Zero(m);
  X0.head(n) = hopf.equilibrium;
  const double e1 = st.start_amplitude * tr.eps_ref() * std::abs(hopf.eigenvector(tr.phase()));
  for (int i = 0; i < n; ++i) {
    X0(hb.cos_index(1, i)) = st.start_amplitude * tr.eps_ref() * hopf.eigenvector(i).real();
    X0(hb.sin_index(1, i)) = -st.start_amplitude * tr.eps_ref() * hopf.eigenvector(i).imag();
  }
  Eigen::VectorXd z1 = tr.pack(X0, hopf.omega, hopf.parameter);
  int its = 0;
  const Eigen::VectorXd amp_row = tr.unit(ia);
  if (!tr.correct(z1, amp_row, z1(ia), its)) {
    br.end_reason = "the first cycle next to the Hopf point did not converge";
    return br;
  }
  Eigen::VectorXd z2 = z1;
  z2.head(m) *= 1.0;  // same shape, twice the amplitude
  {
    Eigen::VectorXd X = tr.X(z1);
    X.segment(n, m - n) *= 2.0;
    z2 = tr.pack(X, tr.omega(z1), tr.U(z1));
  }
  int its2 = 0;
  if (!tr.correct(z2, amp_row, z2(ia), its2)) {
    br.end_reason = "the second cycle next to the Hopf point did not converge";
    return br;
  }
  (void)e1;
  Eigen::MatrixXd J;
  Eigen::VectorXd t = (z2 - z1) / std::sqrt(tr.wdot(z2 - z1, z2 - z1));
  {
    Eigen::MatrixXd J1;
    tr.jacobian(z1, J1);
    const Eigen::VectorXd t1 = tr.tangent(J1, t);
    br.points.push_back(make_point(z1, t1, its));
    say(br.points.back(), "start");
  }
  tr.jacobian(z2, J);
  t = tr.tangent(J, t);
  br.points.push_back(make_point(z2, t, its2));
  say(br.points.back(), "start");

  Eigen::VectorXd z = z2;
  double ds = st.ds_initial;
  const double cos_turn = std::cos(st.max_turn_deg * kPi / 180.0);
  const double a_start = std::abs(z1(ia));
  // Corrected point at arclength s from (zk, tk): returns success, the point, its tangent, iterations.
  // The chord iterations start from a Jacobian at the predicted point. (Starting them from the
  // previous point's Jacobian was tried: more iterations per step, so the step did not grow and
  // the wing's branch took twice the points.) The new tangent comes from the corrector's last
  // factorisation (no Jacobian and LU at the corrected point: they were a third of the tracing
  // time), except with exact_tangent (the fold location).
  Eigen::MatrixXd Jn;
  auto step_from = [&](const Eigen::VectorXd& zk, const Eigen::VectorXd& tk, double s, Eigen::VectorXd& zn,
                       Eigen::VectorXd& tn, int& it, bool exact_tangent) {
    zn = zk + s * tk;
    const Eigen::VectorXd row = tr.weighted(tk);
    if (exact_tangent) {
      if (!tr.correct(zn, row, row.dot(zk) + s, it, &Jn)) return false;
      tn = tr.tangent(Jn, tk);
      return true;
    }
    return tr.correct(zn, row, row.dot(zk) + s, it, nullptr, nullptr, &tn);
  };
  while (true) {
    if (static_cast<int>(br.points.size()) >= st.max_points) {
      br.end_reason = "max_points (" + std::to_string(st.max_points) + ") reached";
      break;
    }
    Eigen::VectorXd zn, tn;
    int it = 0;
    const bool ok = step_from(z, t, ds, zn, tn, it, false);
    // A sharp turn of the tangent is refused (it may be a jump to another branch) unless the step
    // is already the smallest: then it is a corner of the sampled residual (a sample crossing the
    // kink of a nonsmooth term such as the stall onset) and is accepted.
    const bool at_min = ds <= st.ds_min * (1 + 1e-12);
    if (!ok || (tr.wdot(tn, t) < cos_turn && !at_min)) {
      if (at_min) {
        char line[200];
        std::snprintf(line, sizeof line, "the corrector failed at the smallest step (ds_min = %g) after U = %.6g",
                      st.ds_min, tr.U(z));
        br.end_reason = line;
        break;
      }
      ds = std::max(st.ds_min, 0.5 * ds);
      continue;
    }
    const double Un = tr.U(zn);
    if (Un < st.parameter_min || Un > st.parameter_max) {
      br.end_reason = Un > st.parameter_max ? "reached the largest speed (" + std::to_string(st.parameter_max) + ")"
                                            : "reached the smallest speed (" + std::to_string(st.parameter_min) + ")";
      break;
    }
    // Fold between z and zn?
    if (st.locate_folds && (t(iU) > 0) != (tn(iU) > 0)) {
      double a = 0, b = ds, ga = t(iU), gb = tn(iU);
      Eigen::VectorXd zf = zn, tf = tn;
      int itf = it, side = 0;
      for (int k = 0; k < 30; ++k) {
        const double s = (a * gb - b * ga) / (gb - ga);
        Eigen::VectorXd zs, ts;
        int its3 = 0;
        if (!step_from(z, t, s, zs, ts, its3, true)) break;
        zf = zs;
        tf = ts;
        itf = its3;
        const double g = ts(iU);
        if (std::abs(g) < 1e-6 || std::abs(b - a) < 1e-10 * ds) break;
        if ((g > 0) == (ga > 0)) {
          a = s;
          ga = g;
          if (side == -1) gb *= 0.5;  // Illinois
          side = -1;
        } else {
          b = s;
          gb = g;
          if (side == 1) ga *= 0.5;
          side = 1;
        }
      }
      BranchPoint fp = make_point(zf, tf, itf);
      fp.fold = true;
      br.folds.push_back(static_cast<int>(br.points.size()));
      br.points.push_back(fp);
      say(fp, "fold");
    }
    BranchPoint p = make_point(zn, tn, it);
    br.points.push_back(p);
    say(p, "");
    z = zn;
    t = tn;
    if (p.output_rms > st.max_output_rms) {
      br.end_reason = "output rms above max_output_rms";
      break;
    }
    if (std::abs(z(ia)) < 0.5 * a_start) {
      br.end_reason = "the branch returned to the equilibrium (amplitude below the start amplitude)";
      break;
    }
    if (it <= st.newton_fast)
      ds = std::min(st.ds_max, 1.5 * ds);
    else if (it >= st.newton_max - 2)
      ds = std::max(st.ds_min, 0.7 * ds);
  }
  (void)iw;
  sys.set_parameter(tr.U(z));
  if (defer_stability && !br.points.empty()) {
    const auto ts0 = std::chrono::steady_clock::now();
    const int count = int(br.points.size());
    std::vector<std::exception_ptr> errors(static_cast<size_t>(count));
    sys.parallel_for(count, [&](ParametricSystem& s, int i) {
      try {
        assess_stability(hb, s, br.points[size_t(i)], st.stability, st.floquet_steps, st.floquet_tolerance,
                         st.floquet_max_steps);
      } catch (...) {
        errors[size_t(i)] = std::current_exception();
      }
    });
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    int stable = 0;
    for (const BranchPoint& p : br.points) {
      if (!p.floquet_reliable) ++br.floquet_unreliable;
      br.floquet_steps_total += p.floquet_steps_total;
      stable += p.stable ? 1 : 0;
    }
    br.stability_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts0).count();
    if (st.progress) {
      char line[200];
      std::snprintf(line, sizeof line, "hb N=%d Floquet stability of %d cycles: %d stable, %d unstable", hb.harmonics(),
                    count, stable, count - stable);
      st.progress(line);
    }
  }
  br.jacobians = tr.jacobians;
  br.residuals = tr.residuals;
  br.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return br;
}

}  // namespace halewing::aeroelastic
