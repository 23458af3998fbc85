#include "core/fitting/local_fit.h"

#include <algorithm>
#include <cmath>

namespace remesh::fitting {

namespace {

constexpr double kRankTol = 1e-8;    // §1.7 pivot tolerance (column-scaled matrix)
constexpr double kWeightEps = 1e-2;  // §1.6 epsilon
constexpr double kGuardAbs = 0.05;   // §1.7 safeguard thresholds
constexpr double kGuardRel = 1.05;

// out[j] = x^j / j!, j = 0..d
inline void scaled_powers(double x, int d, double* out) {
  out[0] = 1.0;
  for (int j = 1; j <= d; ++j) out[j] = out[j - 1] * x / j;
}

}  // namespace

double compute_weights(const double* u, const double* v, const double* gamma, int m, int d,
                       double* w) {
  double h2 = 0;
  for (int i = 0; i < m; ++i) h2 += u[i] * u[i] + v[i] * v[i];
  h2 = m > 0 ? h2 / m : 0.0;
  const double inv_h2 = h2 > 0 ? 1.0 / h2 : 0.0;
  const int half = d / 2;
  const bool odd = (d % 2) != 0;
  for (int i = 0; i < m; ++i) {
    if (!(gamma[i] > 0)) {
      w[i] = 0;
      continue;
    }
    const double t = (u[i] * u[i] + v[i] * v[i]) * inv_h2 + kWeightEps;
    double tp = 1.0;
    for (int k = 0; k < half; ++k) tp *= t;
    if (odd) tp *= std::sqrt(t);
    w[i] = gamma[i] / tp;
  }
  return h2;
}

double eval_height(const double* c, int d, double u, double v) {
  double uf[kMaxDegree + 1], vf[kMaxDegree + 1];
  scaled_powers(u, d, uf);
  scaled_powers(v, d, vf);
  double f = 0;
  int i = 0;
  for (int p = 0; p <= d; ++p)
    for (int j = p; j >= 0; --j) f += c[i++] * uf[j] * vf[p - j];
  return f;
}

int LocalFit::factor(const double* u, const double* v, const double* w, int m, int degree,
                     bool interpolatory) {
  deg_req_ = std::clamp(degree, 0, kMaxDegree);
  interp_ = interpolatory;
  m_ = std::clamp(m, 0, kMaxRows);
  deg_ = 0;
  ncols_ = 0;
  rank_ = 0;
  int d = deg_req_;
  if (m_ == 0 || d == 0) return 0;
  while (d > 1 && m_ < num_unknowns(d, interp_)) --d;
  if (m_ < num_unknowns(d, interp_)) return 0;
  const int n = num_unknowns(d, interp_);
  const int m0 = m_;
  ncols_ = n;

  // Weighted Vandermonde matrix, column-major with leading dimension m0.
  double uf[kMaxDegree + 1], vf[kMaxDegree + 1];
  const int pmin = interp_ ? 1 : 0;
  // Weights normalised to max 1 (neutral for the least-squares solution): keeps the
  // safeguard's absolute threshold in data units instead of units of eps^{-d/2}.
  double wmax = 0;
  for (int i = 0; i < m0; ++i) wmax = std::max(wmax, std::abs(w[i]));
  const double winv = wmax > 0 && std::isfinite(wmax) ? 1.0 / wmax : 1.0;
  for (int i = 0; i < m0; ++i) {
    w_[i] = w[i] * winv;
    scaled_powers(u[i], d, uf);
    scaled_powers(v[i], d, vf);
    int c = 0;
    for (int p = pmin; p <= d; ++p)
      for (int j = p; j >= 0; --j) a_[i + (c++) * m0] = w_[i] * uf[j] * vf[p - j];
  }
  // Column scaling.
  for (int c = 0; c < n; ++c) {
    double* col = &a_[c * m0];
    double s = 0;
    for (int i = 0; i < m0; ++i) s += col[i] * col[i];
    s = std::sqrt(s);
    scale_[c] = s;
    if (s > 0) {
      const double inv = 1.0 / s;
      for (int i = 0; i < m0; ++i) col[i] *= inv;
    }
  }
  // Householder QR without pivoting, stopped at the first small pivot.
  int rank = n;
  for (int k = 0; k < n; ++k) {
    double* col = &a_[k * m0];
    double sigma2 = 0;
    for (int i = k; i < m0; ++i) sigma2 += col[i] * col[i];
    const double sigma = std::sqrt(sigma2);
    if (!(sigma >= kRankTol)) {  // also catches NaN
      rank = k;
      break;
    }
    const double x0 = col[k];
    const double alpha = x0 > 0 ? -sigma : sigma;
    col[k] = x0 - alpha;
    const double beta = 1.0 / (sigma * (sigma + std::abs(x0)));
    rdiag_[k] = alpha;
    beta_[k] = beta;
    for (int j = k + 1; j < n; ++j) {
      double* cj = &a_[j * m0];
      double s = 0;
      for (int i = k; i < m0; ++i) s += col[i] * cj[i];
      s *= beta;
      for (int i = k; i < m0; ++i) cj[i] -= s * col[i];
    }
  }
  rank_ = rank;
  while (rank < num_unknowns(d, interp_)) {
    --d;
    if (d == 0) return 0;
  }
  deg_ = d;
  return d;
}

int LocalFit::solve(const double* f, bool safeguard, double* coeffs) {
  const int nfull = num_coeffs(deg_req_);
  for (int i = 0; i < nfull; ++i) coeffs[i] = 0;
  if (deg_ == 0) return 0;
  const int m0 = m_;
  for (int i = 0; i < m0; ++i) rhs_[i] = w_[i] * f[i];
  // Q^T (w o f) with the stored reflectors (only the leading ones are needed).
  const int nq = num_unknowns(deg_, interp_);
  for (int k = 0; k < nq; ++k) {
    const double* col = &a_[k * m0];
    double s = 0;
    for (int i = k; i < m0; ++i) s += col[i] * rhs_[i];
    s *= beta_[k];
    for (int i = k; i < m0; ++i) rhs_[i] -= s * col[i];
  }
  double c[kMaxCoeffs], ref[kMaxDegree + 1];
  int d = deg_;
  const int pmin = interp_ ? 1 : 0;
  for (;;) {
    const int nc = num_unknowns(d, interp_);
    bool downgrade = false;
    for (int p = d; p >= pmin && !downgrade; --p) {
      const int b0 = block_start(p), b1 = std::min(block_start(p + 1), nc);
      for (int i = b1 - 1; i >= b0; --i) {
        double s = rhs_[i];
        for (int j = i + 1; j < nc; ++j) s -= a_[i + j * m0] * c[j];
        c[i] = s / rdiag_[i];
      }
      if (!safeguard || p < 2 || p >= d) continue;
      // Block alone, as if all higher-degree coefficients were zero.
      for (int i = b1 - 1; i >= b0; --i) {
        double s = rhs_[i];
        for (int j = i + 1; j < b1; ++j) s -= a_[i + j * m0] * ref[j - b0];
        ref[i - b0] = s / rdiag_[i];
      }
      for (int i = b0; i < b1; ++i) {
        const double diff = std::abs(c[i] - ref[i - b0]);
        if (diff > kGuardAbs && diff >= kGuardRel * std::abs(ref[i - b0])) {
          downgrade = true;
          break;
        }
      }
    }
    if (!downgrade) break;
    --d;  // p >= 2 and p < d imply d >= 3, so d stays >= 2 here
  }
  const int nc = num_unknowns(d, interp_);
  const int off = interp_ ? 1 : 0;
  for (int i = 0; i < nc; ++i) {
    const double val = c[i] / scale_[i];
    if (!std::isfinite(val)) {
      for (int k = 0; k < nfull; ++k) coeffs[k] = 0;
      return 0;
    }
    coeffs[i + off] = val;
  }
  return d;
}

}  // namespace remesh::fitting
