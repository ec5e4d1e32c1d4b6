#include "modal/mirror_symmetry.hpp"

#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::modal {

namespace {

using Cell = std::array<long long, 3>;

Cell cell_of(const Eigen::Vector3d& point, double size) {
  return {std::llround(point.x() / size), std::llround(point.y() / size), std::llround(point.z() / size)};
}

}  // namespace

std::optional<MirrorMap> mirror_map_of_nodes(const Eigen::Ref<const Eigen::MatrixX3d>& xyz,
                                             double relative_tolerance) {
  const Eigen::Index nodes = xyz.rows();
  const double tolerance = relative_tolerance * std::max(xyz.cwiseAbs().maxCoeff(), 1e-300);
  // Nodes by cells of the tolerance's size: an image within the tolerance lies in one of the 27 cells
  // around the cell of the reflected point.
  std::multimap<Cell, Eigen::Index> cells;
  for (Eigen::Index k = 0; k < nodes; ++k) cells.emplace(cell_of(xyz.row(k).transpose(), tolerance), k);
  MirrorMap mirror{Eigen::VectorXi(3 * nodes), Eigen::VectorXi(3 * nodes)};
  for (Eigen::Index k = 0; k < nodes; ++k) {
    const Eigen::Vector3d image(xyz(k, 0), -xyz(k, 1), xyz(k, 2));
    const Cell centre = cell_of(image, tolerance);
    Eigen::Index match = -1;
    for (long long dx = -1; dx <= 1 && match < 0; ++dx) {
      for (long long dy = -1; dy <= 1 && match < 0; ++dy) {
        for (long long dz = -1; dz <= 1 && match < 0; ++dz) {
          const auto [first, last] = cells.equal_range({centre[0] + dx, centre[1] + dy, centre[2] + dz});
          for (auto it = first; it != last && match < 0; ++it) {
            if ((xyz.row(it->second).transpose() - image).cwiseAbs().maxCoeff() <= tolerance)
              match = it->second;
          }
        }
      }
    }
    if (match < 0) return std::nullopt;
    for (int i = 0; i < 3; ++i) {
      mirror.dof(3 * k + i) = static_cast<int>(3 * match + i);
      mirror.sign(3 * k + i) = i == 1 ? -1 : 1;
    }
  }
  return mirror;
}

void validate(const MirrorMap& mirror, Eigen::Index dof_count, const std::string& source) {
  if (mirror.dof.size() != dof_count || mirror.sign.size() != dof_count) {
    throw InputError(log::cat(source, ": mirror map of ", mirror.dof.size(), " DOFs and ", mirror.sign.size(),
                              " signs for a model of ", dof_count, " DOFs"));
  }
  for (Eigen::Index i = 0; i < dof_count; ++i) {
    const int p = mirror.dof(i);
    if (p < 0 || p >= dof_count || mirror.dof(p) != i) {
      throw InputError(log::cat(source, ": DOF ", i, " mirrors to ", p,
                                ", which is out of range or does not mirror back"));
    }
    if (std::abs(mirror.sign(i)) != 1 || mirror.sign(p) != mirror.sign(i)) {
      throw InputError(log::cat(source, ": DOF ", i, " has mirror sign ", mirror.sign(i), " and its image ",
                                p, " has ", mirror.sign(p), " (both must be the same, +1 or -1)"));
    }
  }
}

double mirror_asymmetry(const Eigen::SparseMatrix<double>& a, const MirrorMap& mirror) {
  // (R A R)_ij = s_i s_j A_p(i)p(j): each column j against column p(j) scattered into a dense work vector
  // (zero where p(j) has no entry), one pass over the entries. An entry of p(j) whose image is absent
  // from j is caught when the column p(j) takes its turn (p is an involution).
  std::vector<double> image(a.rows(), 0.0);
  double largest = 0.0, difference = 0.0;
  for (Eigen::Index j = 0; j < a.outerSize(); ++j) {
    const Eigen::Index pj = mirror.dof(j);
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, pj); it; ++it) image[it.row()] = it.value();
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) {
      const Eigen::Index i = it.row();
      const double reflected = mirror.sign(i) * mirror.sign(j) * image[mirror.dof(i)];
      largest = std::max(largest, std::abs(it.value()));
      difference = std::max(difference, std::abs(it.value() - reflected));
    }
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, pj); it; ++it) image[it.row()] = 0.0;
  }
  return largest > 0.0 ? difference / largest : 0.0;
}

const char* name(Parity parity) {
  return parity == Parity::even ? "even" : "odd";
}

Eigen::SparseMatrix<double> class_basis(const MirrorMap& mirror, Parity parity) {
  const int pi = parity == Parity::even ? 1 : -1;
  const double half = std::sqrt(0.5);
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::Index column = 0;
  for (Eigen::Index i = 0; i < mirror.dof_count(); ++i) {
    const Eigen::Index p = mirror.dof(i);
    if (p == i) {
      if (mirror.sign(i) == pi) entries.emplace_back(i, column++, 1.0);
    } else if (i < p) {
      entries.emplace_back(i, column, half);
      entries.emplace_back(p, column++, pi * mirror.sign(i) * half);
    }
  }
  Eigen::SparseMatrix<double> basis(mirror.dof_count(), column);
  basis.setFromTriplets(entries.begin(), entries.end());
  return basis;
}

Eigen::SparseMatrix<double> class_matrix(const Eigen::SparseMatrix<double>& a, const MirrorMap& mirror,
                                         Parity parity) {
  // Each DOF's column of T and its coefficient there (class_basis): the pair i < p(i) gives column c with
  // 1/√2 at i and π s_i/√2 at p(i); a DOF on the plane of the class's sign 1; any other DOF none (−1).
  const int pi = parity == Parity::even ? 1 : -1;
  const double half = std::sqrt(0.5);
  const Eigen::Index n = mirror.dof_count();
  std::vector<Eigen::Index> column_of(n, -1), representative;
  std::vector<double> weight(n, 0.0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index p = mirror.dof(i);
    if (p == i && mirror.sign(i) == pi) {
      column_of[i] = static_cast<Eigen::Index>(representative.size());
      weight[i] = 1.0;
      representative.push_back(i);
    } else if (i < p) {
      column_of[i] = column_of[p] = static_cast<Eigen::Index>(representative.size());
      weight[i] = half, weight[p] = pi * mirror.sign(i) * half;
      representative.push_back(i);
    }
  }
  // Column d of TᵀAT is Tᵀ A t_d, t_d = w_j e_j + w_p e_p for the pair (j, p) (e_j on the plane) (2.6j):
  // the gather of columns j and p's entries into their classes, rows up to d only (the upper triangle).
  // Both columns, though one would do in exact arithmetic: the assembled A commutes with R only to
  // round-off (~30 ε max |A|), which one column alone would put into the pencil.
  const Eigen::Index size = static_cast<Eigen::Index>(representative.size());
  std::vector<Eigen::Triplet<double>> upper;
  upper.reserve(static_cast<std::size_t>(a.nonZeros() / 2));
  std::vector<double> sum(size, 0.0);
  std::vector<Eigen::Index> touched, last_column(size, -1);
  for (Eigen::Index d = 0; d < size; ++d) {
    const Eigen::Index j = representative[d];
    for (const Eigen::Index k : {j, static_cast<Eigen::Index>(mirror.dof(j))}) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it) {
        const Eigen::Index c = column_of[it.row()];
        if (c < 0 || c > d) continue;
        if (last_column[c] != d) last_column[c] = d, sum[c] = 0.0, touched.push_back(c);
        sum[c] += weight[it.row()] * weight[k] * it.value();
      }
      if (mirror.dof(j) == j) break;  // on the plane: one column
    }
    for (const Eigen::Index c : touched) upper.emplace_back(c, d, sum[c]);
    touched.clear();
  }
  Eigen::SparseMatrix<double> triangle(size, size);
  triangle.setFromTriplets(upper.begin(), upper.end());
  return triangle.selfadjointView<Eigen::Upper>();
}

std::optional<Eigen::VectorXi> mode_parities(const MirrorMap& mirror, const Eigen::MatrixXd& shapes,
                                             double tolerance) {
  Eigen::VectorXi parity(shapes.cols());
  for (Eigen::Index j = 0; j < shapes.cols(); ++j) {
    const auto phi = shapes.col(j);
    double even = 0.0, odd = 0.0;  // max |φ − Rφ|, max |φ + Rφ|
    for (Eigen::Index i = 0; i < phi.size(); ++i) {
      const double image = mirror.sign(i) * phi(mirror.dof(i));
      even = std::max(even, std::abs(phi(i) - image));
      odd = std::max(odd, std::abs(phi(i) + image));
    }
    const double bound = tolerance * phi.cwiseAbs().maxCoeff();
    if (even <= bound)
      parity(j) = 1;
    else if (odd <= bound)
      parity(j) = -1;
    else
      return std::nullopt;
  }
  return parity;
}

DofQuadrature class_quadrature(const MirrorMap& mirror) {
  DofQuadrature quadrature;
  for (Eigen::Index i = 0; i < mirror.dof_count(); ++i) {
    const Eigen::Index p = mirror.dof(i);
    if (i > p) continue;
    quadrature.dofs.push_back(i);
    quadrature.weights.push_back(i < p ? 2.0 : 1.0);
  }
  return quadrature;
}

Eigen::MatrixXd project_by_class(const Eigen::SparseMatrix<double>& x, const Eigen::VectorXi& parity,
                                 const MirrorMap& mirror, const std::string& what,
                                 const SparseProjection& projection) {
  if (const double asymmetry = mirror_asymmetry(x, mirror); !(asymmetry <= kProjectedMirrorInvariance)) {
    throw NumericalError(log::cat("projection: ", what,
                                  " does not commute with the reflection (max |RXR - X| / ",
                                  "max |X| = ", asymmetry, "), so it would couple the even and odd modes"));
  }
  const DofQuadrature quadrature = class_quadrature(mirror);
  Eigen::MatrixXd projected = Eigen::MatrixXd::Zero(parity.size(), parity.size());
  for (const int sign : {1, -1}) {
    std::vector<Eigen::Index> modes;
    for (Eigen::Index j = 0; j < parity.size(); ++j) {
      if (parity(j) == sign) modes.push_back(j);
    }
    if (modes.empty()) continue;
    projected(modes, modes) = projection(x, modes, quadrature);
  }
  return projected;
}

}  // namespace railmodal::modal
