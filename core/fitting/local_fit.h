#pragma once
/// @file local_fit.h
/// Weighted least-squares bivariate height fit on raw (u, v, f, w) arrays (docs/ALGORITHMS.md
/// §1.5-§1.7): factorial monomial basis, column scaling, Householder QR without pivoting that
/// stops at the first small pivot, degree reduction and the safeguarded back-substitution.
/// The factorisation is kept, so one `factor` can serve several right-hand sides (e.g. the
/// three coordinate columns of a Laplace-Beltrami operator, §11.2).

#include <array>

namespace remesh::fitting {

inline constexpr int kMaxDegree = 6;
inline constexpr int kMaxStencil = 128;  ///< stencil truncation (§1.3, MAXNPNTS)
inline constexpr int kMaxRows = kMaxStencil + 1;  ///< + centre row (approximating fits)
inline constexpr int kMaxCoeffs = (kMaxDegree + 1) * (kMaxDegree + 2) / 2;

/// Number of monomials of total degree <= d: (d+1)(d+2)/2.
constexpr int num_coeffs(int d) { return d < 0 ? 0 : (d + 1) * (d + 2) / 2; }
/// Number of unknowns: num_coeffs(d), minus the constant column when interpolatory.
constexpr int num_unknowns(int d, bool interpolatory) {
  return num_coeffs(d) - (interpolatory && d >= 0 ? 1 : 0);
}
/// Exponents (j, k) of coefficient `i` in the ordering of §1.5: (0,0); (1,0),(0,1); (2,0),...
constexpr std::array<int, 2> monomial_exponents(int i) {
  int p = 0;
  while (num_coeffs(p) <= i) ++p;
  const int j = p - (i - num_coeffs(p - 1));
  return {j, p - j};
}

/// Row weights of §1.6: w_i = gamma_i ((u_i^2+v_i^2)/hbar^2 + 1e-2)^(-d/2), hbar^2 the mean
/// of u_i^2+v_i^2. Rows with gamma_i <= 0 get weight 0 (callers drop them beforehand).
/// @param d exponent degree (the requested fitting degree).
/// @return hbar^2 (0 when every point sits at the origin; all weights are then 1*gamma).
double compute_weights(const double* u, const double* v, const double* gamma, int m, int d,
                       double* w);

/// Evaluates sum_i c_i u^j v^k/(j!k!) for coefficients c[0..num_coeffs(d)).
double eval_height(const double* c, int d, double u, double v);

/// Reusable WLS solver with fixed-size storage for up to kMaxRows x kMaxCoeffs (no heap).
/// Not thread-safe: use one per thread.
class LocalFit {
 public:
  /// Builds the weighted, column-scaled Vandermonde matrix and factorises it.
  /// Rows are the m points (u_i, v_i) with weights w_i (plus, when !interpolatory, the caller
  /// includes the centre (0,0) as an ordinary row). Applies the point-count and rank
  /// reductions of §1.7.
  /// @param m number of rows, m <= kMaxRows (extra rows are ignored).
  /// @return the degree after both reductions (0 = flat fit: every solve returns zeros).
  int factor(const double* u, const double* v, const double* w, int m, int degree,
             bool interpolatory);

  /// Solves for the right-hand side f (unweighted data values of the factorised rows).
  /// @param safeguard apply the oscillation guard of §1.7 (may lower the degree further).
  /// @param coeffs output, num_coeffs(degree passed to factor) entries; entries above the
  ///        returned degree and c00 (interpolatory) are 0.
  /// @return deg_out, the degree actually used (0 = flat).
  int solve(const double* f, bool safeguard, double* coeffs);

  int degree() const { return deg_; }            ///< degree after factor's reductions
  int requested_degree() const { return deg_req_; }
  int rows() const { return m_; }

 private:
  int block_start(int p) const { return num_coeffs(p - 1) - (interp_ ? 1 : 0); }

  int m_ = 0, deg_ = 0, deg_req_ = 0, ncols_ = 0, rank_ = 0;
  bool interp_ = true;
  std::array<double, kMaxRows * kMaxCoeffs> a_;  ///< column-major, ld m_; not zeroed (30 KB)
  std::array<double, kMaxRows> w_{};
  std::array<double, kMaxCoeffs> scale_{}, rdiag_{}, beta_{};
  std::array<double, kMaxRows> rhs_{};
};

}  // namespace remesh::fitting
