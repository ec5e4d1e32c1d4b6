// The eigenvalues of linear bodies coupled by a low-rank feedback, from the bodies' own poles
// (docs/formulation.md §6.8, eqs. 6.148–6.153). With nc coupling variables, the coupled eigenvalues are the
// roots s of
//
//     p(s) = Π_p (s − λ_p) · Π_g det(s − T_g) · det F(s),
//     F(s) = F∞ − Σ_p a_p b_pᵀ / (s − λ_p) − Σ_g A_g (s − T_g)⁻¹ B_g                      (6.148)
//
// (λ_p the bodies' simple eigenvalues with their rank-one residues in the coupling variables, T_g the small
// exact blocks of their defective or ill-conditioned parts), a polynomial of degree N (the coupled state
// size), whose roots this finds all at once by the Ehrlich–Aberth iteration in O(N²) per sweep instead of the
// O(N³) of a dense eigen-decomposition of the coupled state matrix.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <nlohmann/json.hpp>
#include <vector>

namespace railmodal::solver {

using Complex = std::complex<double>;

struct PoleExpansion {
  Eigen::MatrixXcd constant;  // F∞ (nc × nc)
  Eigen::VectorXcd poles;     // λ_p (every one, conjugates included)
  Eigen::MatrixXcd observed;  // a_p as columns (nc × P)
  Eigen::MatrixXcd driven;    // b_p as columns (nc × P)
  struct Block {
    Eigen::MatrixXcd matrix;    // T_g (nb × nb)
    Eigen::MatrixXcd observed;  // A_g (nc × nb)
    Eigen::MatrixXcd driven;    // B_g (nb × nc)
    // ‖A_g‖ and ‖B_g‖ as large as the block's outputs and loads could make them (‖Q‖‖Y Z‖, ‖W 𝔹‖‖P‖): a
    // block whose A_g or B_g is below 1e-4 of it is seen or driven by the contacts only through the error of
    // its shapes, and is deflated (6.150); 0: no such scale.
    double observed_scale = 0.0, driven_scale = 0.0;
  };
  std::vector<Block> blocks;

  Eigen::Index coupling_size() const { return constant.rows(); }
  Eigen::MatrixXcd characteristic(Complex s) const;             // F(s) (6.148)
  Eigen::MatrixXcd characteristic_derivative(Complex s) const;  // F'(s)
};

// One coupled eigenvalue.
struct CoupledRoot {
  Complex value;
  // Where it came from: a pole of the expansion (index into poles) it stayed with because its residue is
  // negligible (deflated: the pole itself is the coupled eigenvalue, F does not see it), −1 for a root of
  // det F, −2 − g for an eigenvalue of a deflated block g.
  Eigen::Index deflated_pole = -1;
  double last_correction = 0.0;  // |Δs| of the last Aberth sweep (0 for deflated ones)
};

struct RationalRootOptions {
  double tolerance = 1e-13;  // stop when every |Δs| ≤ tolerance (|s| + 1e-9 ρ), ρ the largest |λ_p|
  int max_sweeps = 200;
};

struct RationalRoots {
  std::vector<CoupledRoot> roots;  // N of them, conjugates included
  int sweeps = 0;
  double largest_correction = 0.0;  // max over roots of last_correction / (|s| + 1e-9 ρ)
  // F without the deflated poles and blocks: the function whose roots the non-deflated ones are, to take
  // null vectors and residues of (at a root on a deflated pole F itself is infinite).
  PoleExpansion reduced;
  nlohmann::json diagnostics() const;
};

// All N roots of p(s) (6.149–6.151). NumericalError if the sweeps do not converge to 1e-8 (the accuracy of
// a root of multiplicity two); below the tolerance but above 1e-8 the roots are kept and reported.
RationalRoots coupled_roots(const PoleExpansion& expansion, const RationalRootOptions& options = {});

// Right and left null vectors z, w of F(s) at a root (F: the RationalRoots' reduced expansion) (F z = 0, wᵀ F
// = 0, unit 2-norm; the smallest singular pair) and the residue of F⁻¹ there, z wᵀ / (wᵀ F'(s) z) (6.152).
struct RootVectors {
  Eigen::VectorXcd right, left;
  Eigen::MatrixXcd residue;
};
RootVectors root_vectors(const PoleExpansion& expansion, Complex root);

}  // namespace railmodal::solver
