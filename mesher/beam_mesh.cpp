#include "mesher/beam_mesh.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::mesher {

double BeamMesh::element_length(Eigen::Index element) const {
  const double h = x(elements(element, 1)) - x(elements(element, 0));
  return (cyclic && h <= 0.0) ? h + length : h;
}

BeamMesh uniform_cyclic_mesh(double length, int elements) {
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw InputError(log::cat("beam mesh: length must be positive and finite, got ", length));
  }
  if (elements < 2 || elements % 2 != 0) {
    throw InputError(
        "beam mesh: the number of elements must be even and at least 2 (a node must sit at x = 0), got " +
        std::to_string(elements));
  }
  BeamMesh mesh;
  mesh.length = length;
  mesh.cyclic = true;
  const double h = length / elements;
  // x_i = (i − n/2) h rather than −L/2 + i h, so the contact node is exactly at 0.
  mesh.x = Eigen::VectorXd::NullaryExpr(elements, [&](Eigen::Index i) { return (i - elements / 2) * h; });
  mesh.elements.resize(elements, 2);
  for (int e = 0; e < elements; ++e) {
    mesh.elements(e, 0) = e;
    mesh.elements(e, 1) = (e + 1) % elements;  // the closing element ends at node 0
  }
  mesh.contact_node = elements / 2;
  return mesh;
}

Eigen::VectorXi nearest_nodes(const BeamMesh& mesh, const std::vector<double>& positions) {
  Eigen::VectorXi nodes(static_cast<Eigen::Index>(positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!(std::abs(positions[i]) <= 0.5 * mesh.length)) {
      throw InputError(log::cat("beam mesh: output position ", positions[i], " m lies outside [",
                                -0.5 * mesh.length, ", ", 0.5 * mesh.length, "] m"));
    }
    Eigen::Index nearest = 0;
    (mesh.x.array() - positions[i]).abs().minCoeff(&nearest);
    nodes(static_cast<Eigen::Index>(i)) = static_cast<int>(nearest);
  }
  return nodes;
}

void write_beam_mesh(const BeamMesh& mesh, io::ArtifactWriter& writer) {
  writer.write("nodes/x", mesh.x, "m");
  writer.write("elements/first_node", Eigen::VectorXi(mesh.elements.col(0)), "index");
  writer.write("elements/second_node", Eigen::VectorXi(mesh.elements.col(1)), "index");
  writer.write("node_sets/contact", Eigen::VectorXi(Eigen::VectorXi::Constant(1, mesh.contact_node)),
               "index");
  writer.write("node_sets/output", mesh.output_nodes, "index");
  writer.set_attribute("", "length", mesh.length);
  writer.set_attribute("", "cyclic", static_cast<long long>(mesh.cyclic ? 1 : 0));
}

namespace {

void check_node_indices(const io::ArtifactReader& reader, const std::string& dataset,
                        const Eigen::VectorXi& nodes, Eigen::Index node_count) {
  for (Eigen::Index i = 0; i < nodes.size(); ++i) {
    if (nodes(i) < 0 || nodes(i) >= node_count) {
      throw InputError("file '" + reader.path().string() + "', dataset '" + dataset + "': node index " +
                       std::to_string(nodes(i)) + " out of range [0, " + std::to_string(node_count) + ")");
    }
  }
}

double required_attribute(const io::ArtifactReader& reader, const std::string& key) {
  const auto value = reader.numeric_attribute("", key);
  if (!value) throw InputError("file '" + reader.path().string() + "': missing root attribute '" + key + "'");
  return *value;
}

}  // namespace

BeamMesh read_beam_mesh(const std::filesystem::path& path) {
  const io::ArtifactReader reader(path, kBeamMeshSchema, kBeamMeshSchemaVersion, kBeamMeshSchemaVersion);
  BeamMesh mesh;
  mesh.x = reader.read_vector("nodes/x");
  const Eigen::VectorXi first = reader.read_index_vector("elements/first_node");
  const Eigen::VectorXi second = reader.read_index_vector("elements/second_node", first.size());
  const Eigen::VectorXi contact = reader.read_index_vector("node_sets/contact", 1);
  mesh.output_nodes = reader.read_index_vector("node_sets/output");
  mesh.length = required_attribute(reader, "length");
  mesh.cyclic = required_attribute(reader, "cyclic") != 0.0;
  if (!(mesh.length > 0.0))
    throw InputError("file '" + path.string() + "': root attribute 'length' must be positive");
  if (mesh.x.size() < 2 || first.size() < 1) {
    throw InputError("file '" + path.string() +
                     "', datasets 'nodes/x', 'elements/*': a beam mesh needs two nodes and one element");
  }
  check_node_indices(reader, "elements/first_node", first, mesh.node_count());
  check_node_indices(reader, "elements/second_node", second, mesh.node_count());
  check_node_indices(reader, "node_sets/contact", contact, mesh.node_count());
  check_node_indices(reader, "node_sets/output", mesh.output_nodes, mesh.node_count());
  mesh.elements.resize(first.size(), 2);
  mesh.elements.col(0) = first;
  mesh.elements.col(1) = second;
  mesh.contact_node = contact(0);
  validate_geometry(mesh, "file '" + path.string() + "'");
  return mesh;
}

void validate_geometry(const BeamMesh& mesh, const std::string& source) {
  // Coincident nodes: closer than 1e-9 L, far below any element a mesher makes on purpose (1 cm on a 42 m
  // rail is 2.4e-4 L) and far above the round-off of stored coordinates (1e-16 L).
  const double tolerance = 1e-9 * mesh.length;
  const Eigen::Index n = mesh.node_count();
  auto at = [&](Eigen::Index i) { return log::cat("node ", i, " (x = ", mesh.x(i), " m)"); };
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const double gap = mesh.x(i + 1) - mesh.x(i);
    if (!(gap > tolerance)) {
      throw InputError(source + ", dataset 'nodes/x': " + at(i + 1) +
                       (std::abs(gap) <= tolerance
                            ? log::cat(" coincides with ", at(i), " (within ", tolerance, " m = 1e-9 L)")
                            : log::cat(" lies before ", at(i), "; nodes must be numbered in increasing x")));
    }
  }
  if (mesh.cyclic && !(mesh.x(n - 1) - mesh.x(0) < mesh.length - tolerance)) {
    throw InputError(source + ", dataset 'nodes/x': the nodes span " + log::cat(mesh.x(n - 1) - mesh.x(0)) +
                     " m, not less than the cyclic length L = " + log::cat(mesh.length) +
                     " m (the last node would meet the first)");
  }
  // Gap i lies between nodes i and i + 1; gap n − 1 is a cyclic mesh's closure from the last node to node 0.
  const Eigen::Index gaps = mesh.cyclic ? n : n - 1;
  std::vector<Eigen::Index> element_of_gap(static_cast<std::size_t>(gaps), -1);
  const std::string datasets = source + ", datasets 'elements/first_node', 'elements/second_node': element ";
  for (Eigen::Index e = 0; e < mesh.element_count(); ++e) {
    const int a = mesh.elements(e, 0), b = mesh.elements(e, 1);
    const std::string element = log::cat(e, " (nodes ", a, " -> ", b, ")");
    if (a == b) throw InputError(datasets + element + " has zero length: it joins a node to itself");
    Eigen::Index gap = -1;
    if (b == a + 1) {
      gap = a;
    } else if (mesh.cyclic && a == n - 1 && b == 0) {
      gap = n - 1;
    } else {
      throw InputError(datasets + element +
                       " does not join neighbouring nodes (first node i, second node i + 1" +
                       (mesh.cyclic ? std::string(", or the last node and node 0 to close the cycle)")
                                    : std::string(")")));
    }
    Eigen::Index& owner = element_of_gap[static_cast<std::size_t>(gap)];
    if (owner >= 0)
      throw InputError(datasets + element + " doubles element " + log::cat(owner) + " over the same span");
    owner = e;
  }
  for (Eigen::Index gap = 0; gap < gaps; ++gap) {
    if (element_of_gap[static_cast<std::size_t>(gap)] < 0)
      throw InputError(source + ", datasets 'elements/*': no element joins node " + log::cat(gap) +
                       " to node " + log::cat((gap + 1) % n) + " (the beam is cut there)");
  }
}

}  // namespace railmodal::mesher
