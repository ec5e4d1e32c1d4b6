// The linearised wheelset/track model (docs/formulation.md §6.8, eqs. 6.140–6.159; the reference study's
// §3.3): the bodies of the coupled model, each linear about the quasi-static state, coupled through the
// contact law linearised there (contact/linearised_contact.hpp). The coupling is of low rank (one
// variable per contact, the normal approach), so everything follows from the bodies' own pole expansions:
// the bodies' and the coupled system's receptances in closed form (6.145–6.147), the coupled eigenvalues as
// the roots of a rational characteristic function (solver/rational_spectrum.hpp), their eigenvectors and
// the analytic response to the rails' roughness (6.154–6.157), each in O(N) per frequency, root or step.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <vector>

#include "contact/linearised_contact.hpp"
#include "solver/coupled_bodies.hpp"
#include "solver/coupled_integrators.hpp"
#include "solver/rational_spectrum.hpp"
#include "solver/wheelset_track.hpp"

namespace railmodal::solver {

using Eigen::MatrixXcd;

// One linearised contact between a wheel body's contact point and a rail body's.
struct LinearContactPoint {
  Index wheel_body = 0, rail_body = 0;  // indices into the CoupledBodies
  Index wheel_output = 0,
        rail_output = 0;  // first of the point's three displacement outputs (x, y, z, model frame)
  Index wheel_load = 0, rail_load = 0;  // first of its three loads
  contact::LinearisedContact law;
};

// The contacts of the coupled wheelset/two-rail model (6.158): the left wheel on the left rail, the right
// wheel on the right rail, each linearised about its quasi-static contact; `sides` chooses which (one for the
// single wheel on one rail: the other rail and wheel then move on their own).
std::vector<LinearContactPoint> wheelset_track_contacts(const WheelsetTrackModel& model,
                                                        const contact::WheelsetQuasiStaticState& state,
                                                        const contact::LinearisationSettings& settings,
                                                        const std::vector<contact::Side>& sides = {
                                                            contact::Side::left, contact::Side::right});

// A body's residual flexibility beyond the quasi-static R_b, for receptances (docs/formulation.md eq. 5.7):
// R_b(s) = R_b + s R₁ + s² R₂ on its outputs and loads. The time-domain model, its roots and its response
// keep R_b alone (they have no ḟ, f̈ to carry the rest).
struct ResidualSeries {
  MatrixXd first_order, second_order;  // R₁ (ny × nl, m s/N), R₂ (m s²/N); empty: none
};

// The three bodies' series of the wheelset/track model (the rails' in the model frame, T R Tᵀ as their R,
// eq. 6.131), from their static corrections. InputError naming the body whose correction has none (made by
// truncation to another mode count, or before static schema version 4).
std::vector<ResidualSeries> wheelset_track_residual_series(const ModalBodyData& wheelset,
                                                           const ModalBodyData& rail,
                                                           const contact::WheelsetQuasiStaticState& state);

// The P2 check's wheel (the reference study's single-degree-of-freedom sanity case): a rigid mass M that
// moves along the contact normal n alone, as one mass-normalised coordinate q = √M u (M = 1, no stiffness,
// load and output rows n/√M).
DenseSecondOrderSystem rigid_wheel_along_normal(double mass, const Eigen::Vector3d& normal);

// The root near `guess` of the mass on the Hertz spring k on the rail's receptance (6.158a):
// 1 + k/(M s²) + k nᵀ H_r(s) n = 0, by a scalar Newton iteration (NumericalError if it does not converge).
Complex mass_on_rail_root(double mass, double stiffness,
                          const std::function<Complex(Complex)>& rail_normal_receptance, Complex guess);

// One coupled eigenvalue with what its mode is made of.
struct CoupledMode {
  Complex eigenvalue;                         // s = σ + iω (1/s)
  std::vector<Eigen::VectorXcd> coordinates;  // each body's modal coordinates q_b of the eigenvector (6.154)
  Eigen::VectorXd energy_share;               // each body's share of the kinetic energy (sums to 1) (6.155)
  bool deflated = false;                      // a body's own eigenvalue the contacts do not move (6.150)
  double frequency_hz() const { return eigenvalue.imag() / (2.0 * 3.14159265358979323846); }
};

// The coupled system assembled as one dense second-order system (6.144), for direct checks:
// M q'' + C q' + K q = B_p p + B_r r (p the bodies' external loads, stacked; r the roughness under each
// contact), y = Y q + D_p p + D_r r (the stacked displacement outputs).
struct AssembledLinearSystem {
  MatrixXd mass, damping, stiffness, external_load, roughness_load, output_rows, external_feedthrough,
      roughness_feedthrough;
  // A direct dense solve at s: y = (Y (s²M + sC + K)⁻¹ B_p + D_p) p, the receptance (6.147) is checked by.
  MatrixXcd receptance(Complex s) const;
};

class LinearisedModel {
 public:
  // The bodies (and the contacts' indices into them) must outlive the model. InputError for a contact
  // naming a body or a row that does not exist, or for a law with a non-finite or non-positive stiffness.
  // Builds one state-space basis per distinct linear part (the rails share one), like the decoupled scheme.
  LinearisedModel(const CoupledBodies& bodies, std::vector<LinearContactPoint> contacts,
                  const DecoupledOptions& spectral = {});
  ~LinearisedModel();

  Index contact_count() const { return static_cast<Index>(contacts_.size()); }
  const CoupledBodies& bodies() const { return bodies_; }
  const std::vector<LinearContactPoint>& contacts() const { return contacts_; }
  double setup_seconds() const { return setup_seconds_; }
  nlohmann::json diagnostics() const;

  // Body b alone, its static correction included (6.145): H_b(s) = Y_b (s²M + sC + K)⁻¹ B_b + R_b.
  MatrixXcd body_receptance(Index b, Complex s) const;
  // All bodies, uncoupled: blockdiag_b H_b(s) over the stacked displacement outputs and loads; with one
  // series per body, each H_b(s) + s R₁ + s² R₂ (6.145a).
  MatrixXcd uncoupled_receptance(Complex s) const;
  MatrixXcd uncoupled_receptance(Complex s, const std::vector<ResidualSeries>& series) const;
  // The coupled system's (6.147): H + H P F(s)⁻¹ Qᵀ H, stacked like uncoupled_receptance, from the bodies'
  // receptances at s or from given ones (those with the series).
  MatrixXcd coupled_receptance(Complex s) const;
  MatrixXcd coupled_receptance(const MatrixXcd& uncoupled) const;
  // F(s) = I − Qᵀ H(s) P (6.146), nc × nc, from the receptances (the expansion() gives the same).
  MatrixXcd characteristic(Complex s) const;
  // F(s) as the bodies' pole expansion (6.148).
  const PoleExpansion& expansion() const { return expansion_; }
  // Offsets of body b's displacement outputs and loads in the stacked vectors.
  Index output_offset(Index b) const { return output_offsets_[b]; }
  Index load_offset(Index b) const { return load_offsets_[b]; }

  // Every coupled eigenvalue (conjugates included) (6.149–6.151).
  RationalRoots eigenvalues(const RationalRootOptions& options = {}) const;
  // The modes of the roots with 0 ≤ Im s ≤ 2π frequency_max, ascending in frequency (6.154–6.155).
  std::vector<CoupledMode> modes(const RationalRoots& roots, double frequency_max) const;

  // The assembled system (6.144).
  AssembledLinearSystem assembled() const;

  struct BodyPoles;  // one body's pole expansion (linearised_wheelset_track.cpp)

 private:
  const CoupledBodies& bodies_;
  std::vector<LinearContactPoint> contacts_;
  CoupledBases bases_;
  std::vector<BodyPoles> poles_;     // per body
  std::vector<Index> pole_offsets_;  // body b's poles start at pole_offsets_[b] in expansion_
  std::vector<Index> output_offsets_, load_offsets_;
  MatrixXd observe_, drive_;  // Q (Σ ny × nc) and P (Σ nl × nc) (6.143)
  PoleExpansion expansion_;
  double setup_seconds_ = 0.0;
};

// The roughness under each contact against time (m), the analytic response's input; r(0) = 0.
using ContactRoughness = std::function<void(double t, Eigen::VectorXd& roughness)>;

// The analytic response of the linearised model (6.156–6.157): F(s)⁻¹'s partial fractions over the coupled
// roots, each stepped exactly under the roughness held linear over a step (first-order hold).
struct LinearResponse {
  Eigen::VectorXd time;
  Eigen::MatrixXd approach;  // s_c = n·Δu_c − r_c per contact (contacts × samples): F₃ − N̄ = −k s
  Eigen::MatrixXd normal_force;  // F₃ − N̄ per contact (contacts × samples)
  double setup_seconds = 0.0, stepping_seconds = 0.0;
  double partial_fraction_error = 0.0;  // max relative ‖F⁻¹ − Σ‖ at the check frequencies (6.157)
};
LinearResponse analytic_response(const LinearisedModel& model, const RationalRoots& roots,
                                 const ContactRoughness& roughness, const TimeGrid& grid);

}  // namespace railmodal::solver
