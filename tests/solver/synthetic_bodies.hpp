// Small modal bodies of the coupled wheelset/two-rail model for the tests (docs/formulation.md §6.7): a
// wheelset of a rigid spin, three suspended rigid-body modes and a mode of the left wheel alone, a rail of
// three modes, each with a static correction, and the quasi-static state of S1002 on UIC60 under 120 kN.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <string>

#include "contact/wheel_rail_contact.hpp"
#include "mesher/profile.hpp"
#include "mesher/wheel_profile.hpp"
#include "modal/solid_element.hpp"
#include "solver/wheelset_track.hpp"

namespace railmodal::solver::synthetic {

inline constexpr double kSpeed = 300.0 / 3.6;
inline constexpr double kPi = std::numbers::pi;

inline const contact::WheelsetTrackGeometry& s1002_on_uic60() {
  static const contact::WheelsetTrackGeometry geometry(
      mesher::load_wheel_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/s1002.toml"),
      mesher::load_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml"));
  return geometry;
}

// The S1002/UIC60 wheelset at lateral displacement y under DATA.md §1's axle load.
inline contact::WheelsetQuasiStaticState quasi_static_at(double y) {
  const modal::SolidMaterial steel;
  return contact::quasi_static_state(s1002_on_uic60(), {.lateral_displacement = y,
                                                        .rail_load = 120e3,
                                                        .youngs_modulus = steel.young,
                                                        .poisson_ratio = steel.poisson});
}

inline const contact::WheelsetQuasiStaticState& centred_state() {
  static const contact::WheelsetQuasiStaticState state = quasi_static_at(0.0);
  return state;
}

inline modal::ReducedModel modal_model(const Eigen::VectorXd& hz, double zeta, const Eigen::MatrixXd& rows) {
  const Eigen::Index m = hz.size();
  modal::ReducedModel model;
  model.omega = 2.0 * kPi * hz;
  model.zeta = Eigen::VectorXd::Constant(m, zeta);
  model.G = model.A = model.Cw = model.Kcw = Eigen::MatrixXd::Zero(m, m);
  model.contact_rows = rows;
  model.output_rows = Eigen::MatrixXd::Zero(0, m);
  model.contact_dofs = Eigen::VectorXi::LinSpaced(rows.rows(), 0, static_cast<int>(rows.rows()) - 1);
  model.rigid = Eigen::VectorXi::Zero(m);
  return model;
}

inline modal::StaticCorrection correction(Eigen::Index modes, Eigen::Index dofs, double flexibility) {
  modal::StaticCorrection r;
  r.speed = kSpeed;
  r.modes = modes;
  r.contact = flexibility * Eigen::MatrixXd::Identity(dofs, dofs);
  return r;
}

// Rigid-body shapes of a 1375 kg wheelset at its contact points (right wheel x, y, z, then the left's): the
// spin (rigid), bounce, lateral, roll; and a mode of the left wheel, so that a left/right mix-up shows.
// `damping_ratio`: ζ of the non-rigid modes (0: undamped, for energy checks).
inline ModalBodyData wheelset(double damping_ratio = 0.2) {
  const double mass = 1375.0, polar = 108.0, diametral = 603.0, r0 = 0.46, half = 0.75;
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(6, 5);
  rows(0, 0) = rows(3, 0) = r0 / std::sqrt(polar);  // spin: the bottom points move along x
  rows(2, 1) = rows(5, 1) = 1.0 / std::sqrt(mass);  // bounce
  rows(1, 2) = rows(4, 2) = 1.0 / std::sqrt(mass);  // lateral
  rows(2, 3) = -half / std::sqrt(diametral);        // roll: the right wheel down
  rows(5, 3) = half / std::sqrt(diametral);
  rows(5, 4) = 0.08;  // a mode of the left wheel alone (1/√kg): the wheelset is not symmetric
  ModalBodyData body{
      modal_model((Eigen::VectorXd(5) << 0.0, 300.0, 350.0, 400.0, 900.0).finished(), damping_ratio, rows),
      correction(5, 6, 5e-11)};
  body.model.rigid(0) = 1;
  body.model.zeta(0) = 0.0;
  return body;
}

// A rail of three modes at the contact node (x, y, z of its profile frame), damping ratio ζ.
inline ModalBodyData rail(double damping_ratio = 0.2) {
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(3, 3);
  rows(0, 2) = 0.05;
  rows(1, 1) = 0.06;
  rows(2, 0) = 0.07;
  return {modal_model(Eigen::Vector3d(600.0, 700.0, 1000.0), damping_ratio, rows), correction(3, 3, 8e-11)};
}

// The same bodies with convective rows (formulation eq. 6.160): D_c Φ of the modes and D_c X̂ of the
// corrections, the wheelset's correction rows zero.
inline ModalBodyData convective_wheelset() {
  ModalBodyData body = wheelset();
  body.model.contact_convection = 0.3 * body.model.contact_rows;
  body.model.contact_convection(1, 4) = 0.05;  // 1/(m √kg): a lateral slope of the left wheel's mode
  body.correction->contact_convection = Eigen::MatrixXd::Zero(6, 6);
  return body;
}
inline ModalBodyData convective_rail() {
  ModalBodyData body = rail();
  body.model.contact_convection = Eigen::MatrixXd::Constant(3, 3, 0.02);
  body.correction->contact_convection = (Eigen::Matrix3d() << 1, 2, 0, -1, 3, 1, 0, 2, -2).finished() * 1e-9;
  return body;
}

}  // namespace railmodal::solver::synthetic
