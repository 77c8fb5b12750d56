// Extreme eigenvalues of df/dy by Arnoldi on finite-difference Jacobian-vector products.
#include "crownsph/analysis/spectrum.hpp"

#include <Spectra/GenEigsSolver.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "crownsph/integrators/erk_tables.hpp"

namespace crownsph {

namespace {

constexpr double kPi = 3.14159265358979323846;

// J_s v = S^-1 (f(y + eps S v) - f(y - eps S v)) / (2 eps), S = diag(scale): the Jacobian in the
// scaled variables, whose entries are all of one size.
class JacobianProduct {
 public:
  using Scalar = double;
  JacobianProduct(const Rhs& f, const std::vector<double>& y, const std::vector<double>& scale)
      : f_(f), y_(y), s_(scale), yp_(y.size()), fp_(y.size()), fm_(y.size()) {}
  Eigen::Index rows() const { return static_cast<Eigen::Index>(y_.size()); }
  Eigen::Index cols() const { return rows(); }
  void perform_op(const double* v, double* out) const {
    const std::size_t n = y_.size();
    double vmax = 0;
    for (std::size_t k = 0; k < n; ++k) vmax = std::max(vmax, std::abs(v[k]));
    if (vmax == 0) {
      std::fill(out, out + n, 0.0);
      return;
    }
    const double eps = 1e-6 / vmax;
    for (std::size_t k = 0; k < n; ++k) yp_[k] = y_[k] + eps * s_[k] * v[k];
    f_(yp_.data(), fp_.data());
    for (std::size_t k = 0; k < n; ++k) yp_[k] = y_[k] - eps * s_[k] * v[k];
    f_(yp_.data(), fm_.data());
    for (std::size_t k = 0; k < n; ++k) out[k] = (fp_[k] - fm_[k]) / (2 * eps * s_[k]);
    evaluations_ += 2;
  }
  long evaluations() const { return evaluations_; }

 private:
  const Rhs& f_;
  const std::vector<double>& y_;
  const std::vector<double>& s_;
  mutable std::vector<double> yp_, fp_, fm_;
  mutable long evaluations_ = 0;
};

// A right-half-plane eigenvalue grows at any step: it counts by its imaginary part alone
// (header).
std::complex<double> counted(std::complex<double> l) {
  return l.real() > 0 ? std::complex<double>(0, l.imag()) : l;
}

void sort_by_magnitude(std::vector<std::complex<double>>& ev) {
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
}

}  // namespace

Spectrum jacobian_spectrum(const Rhs& f, const std::vector<double>& y,
                           const std::vector<double>& scale, int nev, int ncv, bool most_damped) {
  const auto n = static_cast<int>(y.size());
  if (!(nev >= 1 && ncv > nev + 1 && ncv <= n))
    throw std::invalid_argument("jacobian_spectrum: need 1 <= nev < ncv - 1 <= n - 1");
  JacobianProduct op(f, y, scale);
  Spectra::GenEigsSolver<JacobianProduct> eigs(op, nev, ncv);
  eigs.init();
  eigs.compute(most_damped ? Spectra::SortRule::SmallestReal : Spectra::SortRule::LargestMagn, 1000,
               1e-8);
  Spectrum s;
  s.converged = eigs.info() == Spectra::CompInfo::Successful;
  const Eigen::VectorXcd ev = eigs.eigenvalues();
  s.eigenvalues.assign(ev.data(), ev.data() + ev.size());
  sort_by_magnitude(s.eigenvalues);
  s.evaluations = op.evaluations();
  return s;
}

Spectrum dense_jacobian_spectrum(const Rhs& f, const std::vector<double>& y,
                                 const std::vector<double>& scale, bool growing_modes) {
  const auto n = static_cast<Eigen::Index>(y.size());
  JacobianProduct op(f, y, scale);
  Eigen::MatrixXd J(n, n);
  std::vector<double> e(y.size(), 0.0);
  for (Eigen::Index k = 0; k < n; ++k) {
    e[k] = 1.0;
    op.perform_op(e.data(), J.col(k).data());
    e[k] = 0.0;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(J, growing_modes);
  Spectrum s;
  s.converged = es.info() == Eigen::Success;
  const Eigen::VectorXcd ev = es.eigenvalues();
  s.eigenvalues.assign(ev.data(), ev.data() + ev.size());
  sort_by_magnitude(s.eigenvalues);
  s.evaluations = op.evaluations();
  if (growing_modes && s.converged && !s.eigenvalues.empty()) {
    const double floor = kGrowingFloor * std::abs(s.eigenvalues.front());
    for (Eigen::Index k = 0; k < n; ++k) {
      if (!(ev[k].real() > floor)) continue;
      const Eigen::VectorXd w = es.eigenvectors().col(k).cwiseAbs2();
      const double total = w.sum();
      GrowingMode m{ev[k], std::vector<double>(y.size())};
      for (Eigen::Index i = 0; i < n; ++i) m.weight[i] = w[i] / total;
      s.growing.push_back(std::move(m));
    }
    std::sort(s.growing.begin(), s.growing.end(),
              [](const auto& a, const auto& b) { return a.lambda.real() > b.lambda.real(); });
  }
  return s;
}

double participation(const std::vector<double>& weight, std::size_t blocks) {
  const std::size_t n = weight.size() / blocks;
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double w = 0;
    for (std::size_t b = 0; b < blocks; ++b) w += weight[b * n + i];
    sum += w;
    sum2 += w * w;
  }
  return sum2 > 0 ? sum * sum / sum2 : 0.0;
}

double largest_stable_step(const std::vector<double>& gamma,
                           const std::vector<std::complex<double>>& eigenvalues) {
  double dt = std::numeric_limits<double>::infinity();
  for (const auto& l : eigenvalues) {
    const std::complex<double> m = counted(l);
    if (std::abs(m) == 0) continue;
    const double theta = m.real() == 0 ? std::copysign(kPi / 2, m.imag()) : std::arg(m);
    dt = std::min(dt, stability_radius(gamma, theta) / std::abs(m));
  }
  return dt;
}

double largest_stable_step(const std::vector<double>& gamma,
                           const std::vector<std::complex<double>>& eigenvalues, double horizon,
                           double growth) {
  std::vector<std::complex<double>> m;
  double rmax = 0;
  for (const auto& l : eigenvalues) {
    m.push_back(counted(l));
    rmax = std::max(rmax, std::abs(m.back()));
  }
  if (rmax == 0) return std::numeric_limits<double>::infinity();
  const double log_g = std::log(growth);
  const auto ok = [&](double dt) {
    double worst = 0;
    for (const auto& l : m) worst = std::max(worst, std::abs(stability_function(gamma, dt * l)));
    return (horizon / dt) * std::log(worst) <= log_g;
  };
  // Up to 40/|lambda|max, and not past the horizon: at least one step.
  return last_good_before_failure(ok, std::min(40.0 / rmax, horizon), 40000);
}

}  // namespace crownsph
