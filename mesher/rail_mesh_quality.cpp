// Jacobian check and volume of the 3D rail mesh (see rail_mesh.hpp).
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.hpp"
#include "mesher/rail_mesh.hpp"
#include "mesher/rail_mesh_element.hpp"
#include "mesher/section_element.hpp"

namespace railmodal::mesher {

namespace {

struct ElementJacobian {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double volume = 0;  // ∫ det J over the element (3x3x3 Gauss)
};

ElementJacobian element_jacobian(const RailMesh& mesh, Eigen::Index element) {
  const Eigen::Matrix<double, 20, 3> x = mesh.element_coordinates(element);
  ElementJacobian j;
  auto det_at = [&](double xi, double eta, double zeta) {
    const double det = (hex20_shape(xi, eta, zeta).dN.transpose() * x).determinant();
    j.min = std::min(j.min, det);
    j.max = std::max(j.max, det);
    return det;
  };
  for (const auto& r : kHex20Reference) det_at(r[0], r[1], r[2]);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        j.volume += kGauss3Weights[a] * kGauss3Weights[b] * kGauss3Weights[c] *
                    det_at(kGauss3Points[a], kGauss3Points[b], kGauss3Points[c]);
  return j;
}

}  // namespace

double hex_jacobian_ratio(const RailMesh& mesh, Eigen::Index element) {
  const ElementJacobian j = element_jacobian(mesh, element);
  return j.max > 0.0 ? j.min / j.max : -1.0;
}

RailMeshQuality check_quality(const RailMesh& mesh) {
  RailMeshQuality q;
  q.min_scaled_jacobian = std::numeric_limits<double>::infinity();
  for (Eigen::Index e = 0; e < mesh.element_count(); ++e) {
    const ElementJacobian j = element_jacobian(mesh, e);
    const double ratio = j.max > 0.0 ? j.min / j.max : -1.0;
    if (ratio <= 0.0) {
      std::ostringstream msg;
      msg << "rail mesh: element " << e << " (layer " << mesh.element_layer[e] << ", section quad "
          << mesh.element_quad[e] << ") has det J <= 0 (ratio " << ratio << ")";
      throw NumericalError(msg.str());
    }
    if (ratio < q.min_scaled_jacobian) {
      q.min_scaled_jacobian = ratio;
      q.worst_element = e;
    }
    q.volume += j.volume;
  }
  const Eigen::VectorXd h = mesh.stations.tail(mesh.layer_count()) - mesh.stations.head(mesh.layer_count());
  q.min_element_length = h.minCoeff();
  q.max_element_length = h.maxCoeff();
  return q;
}

}  // namespace railmodal::mesher
