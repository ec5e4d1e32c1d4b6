// Section meshes and section properties: closed forms for a rectangle, a circle and a rotated rectangle
// (their shear coefficients from the exact flexure solutions, a channel's shear centre),
// the UIC60 figures of DATA.md §2, and the mesh's own invariants (all quadrilaterals, positive Jacobians,
// nodes on the outline, symmetry, contact node, foot bottom, refinement).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "mesher/profile.hpp"
#include "mesher/section_mesh.hpp"
#include "mesher/section_properties.hpp"

namespace rm = railmodal::mesher;
using std::numbers::pi;

namespace {

// The test shapes are smaller than any rail: check_size = false lets them through the size check.
const std::string kHeader =
    "format = \"railmodal.rail_profile\"\nformat_version = 1\nunits = \"m\"\ncheck_size = false\n";

// Width b (along y) by height h, as a mirror half.
rm::Profile rectangle(double b, double h) {
  std::ostringstream t;
  t << kHeader << "symmetry = \"mirror\"\nstart = [0, 0]\nsegments = [\n"
    << "  { type = \"line\", end = [" << b / 2 << ", 0] },\n"
    << "  { type = \"line\", end = [" << b / 2 << ", " << h << "], corner = true },\n"
    << "  { type = \"line\", end = [0, " << h << "], corner = true },\n]\n";
  return rm::parse_profile(t.str(), "rectangle");
}

// Circle of radius r through the origin, centre (0, r), given whole (symmetry none).
rm::Profile circle(double r) {
  std::ostringstream t;
  t << kHeader << "symmetry = \"none\"\nstart = [0, 0]\nsegments = [\n"
    << "  { type = \"arc\", centre = [0, " << r << "], end = [0, " << 2 * r << "], direction = \"ccw\" },\n"
    << "  { type = \"arc\", centre = [0, " << r << "], end = [0, 0], direction = \"ccw\" },\n]\n";
  return rm::parse_profile(t.str(), "circle");
}

// Rectangle b x h rotated by `angle` about its centre (0, c), as a point list (symmetry none).
rm::Profile rotated_rectangle(double b, double h, double angle, double c) {
  std::ostringstream t;
  t.precision(17);
  t << kHeader << "symmetry = \"none\"\npoints = [";
  const double corners[4][2] = {{-b / 2, -h / 2}, {b / 2, -h / 2}, {b / 2, h / 2}, {-b / 2, h / 2}};
  for (const auto& p : corners) {
    const double y = std::cos(angle) * p[0] - std::sin(angle) * p[1];
    const double z = c + std::sin(angle) * p[0] + std::cos(angle) * p[1];
    t << "[" << y << ", " << z << "], ";
  }
  t << "]\n";
  return rm::parse_profile(t.str(), "rotated rectangle");
}

// p turned by `angle` (counter-clockwise in (y, z)) about `centre`.
rm::Point2 rotated(const rm::Point2& p, double angle, const rm::Point2& centre) {
  return centre + Eigen::Rotation2Dd(angle) * (p - centre);
}

// Saint-Venant torsion constant of an a x b rectangle (a >= b), series solution (Timoshenko & Goodier).
double rectangle_torsion(double a, double b) {
  double sum = 0.0;
  for (int n = 1; n < 200; n += 2) sum += std::tanh(n * pi * a / (2 * b)) / std::pow(n, 5);
  return a * b * b * b / 3.0 * (1.0 - 192.0 / std::pow(pi, 5) * (b / a) * sum);
}

// Energy shear coefficient of a rectangle of width b across and depth d along the shear force, from the
// Saint-Venant flexure solution (series in docs/mesher.md, "Shear coefficients and shear centre"), r = b/d:
//   κ = 5(1+ν)² / [6(1+ν)² + ν² r⁴ (1 − (90 r/π⁵) Σ_m tanh(mπ/r)/m⁵)].
double rectangle_kappa(double b, double d, double nu) {
  const double r = b / d;
  double sum = 0.0;
  for (int m = 1; m < 200; ++m) sum += std::tanh(m * pi / r) / std::pow(m, 5);
  return 5 * (1 + nu) * (1 + nu) /
         (6 * (1 + nu) * (1 + nu) + nu * nu * std::pow(r, 4) * (1 - 90 * r / std::pow(pi, 5) * sum));
}

// Channel of height h, flange width b and wall thickness t, web on the left (y from −b/2 to −b/2 + t), the
// flanges reaching y = b/2, foot at z = 0; turned by `angle` about (0, h/2) (symmetry none, a point list).
rm::Profile channel(double b, double h, double t, double angle) {
  std::ostringstream text;
  text.precision(17);
  text << kHeader << "symmetry = \"none\"\npoints = [";
  const double corners[8][2] = {{-b / 2, 0},        {b / 2, 0},     {b / 2, t}, {t - b / 2, t},
                                {t - b / 2, h - t}, {b / 2, h - t}, {b / 2, h}, {-b / 2, h}};
  for (const auto& p : corners) {
    const rm::Point2 q = rotated(rm::Point2(p[0], p[1]), angle, rm::Point2(0, h / 2));
    text << "[" << q.x() << ", " << q.y() << "], ";
  }
  text << "]\n";
  return rm::parse_profile(text.str(), "channel");
}

rm::SectionMesh mesh(const rm::Profile& p, double size) {
  rm::SectionMeshOptions o;
  o.size = size;
  return rm::mesh_section(p, o);
}

void expect_valid(const rm::SectionMesh& m, const rm::Profile& p) {
  for (Eigen::Index q = 0; q < m.quad_count(); ++q) EXPECT_GT(rm::quad_jacobian_ratio(m, q), 0.0) << q;
  EXPECT_GT(m.min_scaled_jacobian, 0.0);
  // Outline nodes (corners and curved mid-side nodes) lie on the exact outline, except mid-side nodes put
  // back on their chords (straightened_edges), which lie within a sagitta of it.
  int off = 0;
  for (Eigen::Index k = 0; k < m.boundary_edges.rows(); ++k) {
    for (int a = 0; a < 3; ++a) {
      const rm::Point2 x = m.nodes.row(m.boundary_edges(k, a)).transpose();
      if (p.distance_to(x) > 1e-12) ++off;
    }
  }
  EXPECT_LE(off, m.straightened_edges);
  EXPECT_EQ(m.nodes(m.contact_node, 0), 0.0);
  EXPECT_NEAR(m.nodes(m.contact_node, 1), p.crown_top().y(), 1e-15);
}

}  // namespace

TEST(SectionProperties, Rectangle) {
  // 60 x 20 mm: all fields are polynomials of low degree on straight-sided quads, so area and second
  // moments are exact to rounding; the warping function is not polynomial, and Q8 at 4 mm gets J to
  // about 1e-4 (it is 12.642 cm⁴ at 8 mm, 12.6394 at 4 mm against the series' 12.6392).
  const double b = 0.06, h = 0.02;
  const rm::Profile p = rectangle(b, h);
  const rm::SectionMesh m = mesh(p, 0.004);
  expect_valid(m, p);
  const rm::SectionProperties s = rm::section_properties(m);
  EXPECT_NEAR(s.area, b * h, 1e-15);
  EXPECT_NEAR(s.centroid.x(), 0.0, 1e-15);
  EXPECT_NEAR(s.centroid.y(), h / 2, 1e-15);
  EXPECT_NEAR(s.I_yy, b * h * h * h / 12, 1e-12 * b * h * h * h);
  EXPECT_NEAR(s.I_zz, h * b * b * b / 12, 1e-12 * h * b * b * b);
  EXPECT_NEAR(s.I_yz, 0.0, 1e-20);
  EXPECT_NEAR(s.torsion_constant, rectangle_torsion(b, h), 3e-4 * rectangle_torsion(b, h));
}

TEST(SectionProperties, TorsionConvergesForASquare) {
  // Square: J = 0.140577 a⁴. At 10 mm (4 x 4 quads) Q8 is 0.12 % high; refining to 4 mm must approach the
  // series value (measured under 0.01 %).
  const double a = 0.04;
  const rm::Profile p = rectangle(a, a);
  const double exact = rectangle_torsion(a, a);
  const double coarse = rm::section_properties(mesh(p, 0.01)).torsion_constant;
  const double fine = rm::section_properties(mesh(p, 0.004)).torsion_constant;
  EXPECT_NEAR(exact / std::pow(a, 4), 0.140577, 1e-6);
  EXPECT_NEAR(coarse, exact, 3e-3 * exact);
  EXPECT_NEAR(fine, exact, 3e-4 * exact);
  EXPECT_LT(std::abs(fine - exact), std::abs(coarse - exact));
}

TEST(SectionProperties, Circle) {
  // R = 20 mm. The quadratic edges approximate the arcs to O(h⁴); at 5 mm the area is within 1e-5.
  // A circle does not warp (ω = 0), so J = I_p = π R⁴ / 2 up to the same geometric error.
  const double r = 0.02;
  const rm::Profile p = circle(r);
  const rm::SectionMesh m = mesh(p, 0.005);
  expect_valid(m, p);
  const rm::SectionProperties s = rm::section_properties(m);
  EXPECT_NEAR(s.area, pi * r * r, 1e-5 * pi * r * r);
  EXPECT_NEAR(s.centroid.y(), r, 1e-6 * r);
  EXPECT_NEAR(s.I_yy, pi * std::pow(r, 4) / 4, 5e-5 * pi * std::pow(r, 4) / 4);
  EXPECT_NEAR(s.I_zz, pi * std::pow(r, 4) / 4, 5e-5 * pi * std::pow(r, 4) / 4);
  EXPECT_NEAR(s.torsion_constant, pi * std::pow(r, 4) / 2, 5e-5 * pi * std::pow(r, 4) / 2);
}

TEST(SectionProperties, RotatedRectangleProductOfInertia) {
  // An asymmetric outline (symmetry none, a point list): I_yz = (I1 − I2)/2 · sin 2θ, I_yy + I_zz invariant.
  const double b = 0.05, h = 0.02, angle = pi / 6, c = 0.04;
  const rm::Profile p = rotated_rectangle(b, h, angle, c);
  const rm::SectionMesh m = mesh(p, 0.004);
  expect_valid(m, p);
  const rm::SectionProperties s = rm::section_properties(m);
  const double I1 = h * b * b * b / 12, I2 = b * h * h * h / 12;  // about the long and the short axis
  EXPECT_NEAR(s.area, b * h, 1e-12);
  EXPECT_NEAR(s.centroid.y(), c, 1e-12);
  EXPECT_NEAR(s.I_yy + s.I_zz, I1 + I2, 1e-9 * (I1 + I2));
  EXPECT_NEAR(s.I_yz, 0.5 * (I1 - I2) * std::sin(2 * angle), 1e-9 * I1);
  EXPECT_NEAR(s.torsion_constant, rectangle_torsion(b, h), 3e-4 * rectangle_torsion(b, h));
}

TEST(SectionProperties, RectangleShearCoefficientsAgainstTheFlexureSeries) {
  // 60 x 20 mm: ν = 0 gives the parabolic shear stress and κ = 5/6 both ways; ν = 0.3 adds the
  // anticlastic (Poisson) shear, strong across the wide side: κ_y = 0.6939 (r = 3), κ_z = 0.8333.
  const double b = 0.06, h = 0.02;
  const rm::SectionMesh m = mesh(rectangle(b, h), 0.004);
  for (double nu : {0.0, 0.3}) {
    const rm::SectionProperties s = rm::section_properties(m, nu);
    std::printf("rectangle, nu = %.1f: kappa_y %.6f (series %.6f), kappa_z %.6f (series %.6f)\n", nu,
                s.kappa_y, rectangle_kappa(b, h, nu), s.kappa_z, rectangle_kappa(h, b, nu));
    EXPECT_EQ(s.poisson, nu);
    EXPECT_NEAR(s.kappa_y, rectangle_kappa(b, h, nu), 1e-4);
    EXPECT_NEAR(s.kappa_z, rectangle_kappa(h, b, nu), 1e-4);
    // Doubly symmetric: the shear centre is the centroid, on the mesh's mirror axis y = 0 to round-off,
    // at z_c to the discretisation error of a mesh that is not mirrored about z = z_c (measured 2e-8 m).
    EXPECT_NEAR(s.shear_centre.x(), 0.0, 1e-12);
    EXPECT_NEAR(s.shear_centre.y(), s.centroid.y(), 1e-5 * h);
  }
  EXPECT_THROW(rm::section_properties(m, 0.5), railmodal::InputError);  // ν outside (−1, ½)
}

TEST(SectionProperties, CircleShearCoefficient) {
  // The flexure solution of the circular cantilever (Timoshenko & Goodier) in κ = V²/(A ∫τ² dA):
  // κ = 6(1+ν)²/(7 + 14ν + 8ν²), 0.8507 at ν = 0.3 (Cowper's, from another definition: 0.8864).
  const double r = 0.02, nu = 0.3;
  const rm::SectionProperties s = rm::section_properties(mesh(circle(r), 0.005), nu);
  const double exact = 6 * (1 + nu) * (1 + nu) / (7 + 14 * nu + 8 * nu * nu);
  std::printf("circle: kappa_y %.6f, kappa_z %.6f (exact %.6f)\n", s.kappa_y, s.kappa_z, exact);
  EXPECT_NEAR(s.kappa_y, exact, 1e-4);
  EXPECT_NEAR(s.kappa_z, exact, 1e-4);
  EXPECT_NEAR((s.shear_centre - s.centroid).norm(), 0.0, 1e-4 * r);
}

TEST(SectionProperties, ChannelShearCentre) {
  // 50 x 100 mm channel, 4 mm walls: thin-walled theory puts the shear centre on the symmetry axis at
  // e = 3 b_f² / (6 b_f + h_w) = 18.0 mm outside the web's centre line (b_f, h_w on the centre lines).
  const double b = 0.05, h = 0.1, t = 0.004;
  const double b_f = b - t / 2, h_w = h - t, e = 3 * b_f * b_f / (6 * b_f + h_w);
  const rm::SectionProperties s = rm::section_properties(mesh(channel(b, h, t, 0.0), 0.002));
  const double y_web = -b / 2 + t / 2;
  std::printf("channel: y_s %.3f mm (thin-walled %.3f), z_s %.4f mm, z_c %.4f mm\n", 1e3 * s.shear_centre.x(),
              1e3 * (y_web - e), 1e3 * s.shear_centre.y(), 1e3 * s.centroid.y());
  // Symmetry about z = h/2, to the discretisation error of a mesh not mirrored about it (measured 4e-7 m).
  EXPECT_NEAR(s.shear_centre.y(), h / 2, 1e-5 * h);
  // The solid section differs from thin-walled theory by O(t/b) in the corners (measured 0.7 % of e).
  EXPECT_NEAR(s.shear_centre.x(), y_web - e, 0.03 * e);
  // Turned by 30°: I_yz ≠ 0, and the shear centre is a point of the section, so it turns with it (the
  // two meshes differ, so to their discretisation error: measured 6e-7 m).
  const double angle = pi / 6;
  const rm::SectionProperties turned = rm::section_properties(mesh(channel(b, h, t, angle), 0.002));
  EXPECT_GT(std::abs(turned.I_yz), 0.1 * turned.I_zz);
  const rm::Point2 expected = rotated(s.shear_centre, angle, rm::Point2(0, h / 2));
  std::printf("channel turned by 30 deg: shear centre off the turned one by %.2e m\n",
              (turned.shear_centre - expected).norm());
  EXPECT_NEAR((turned.shear_centre - expected).norm(), 0.0, 1e-3 * e);
}

TEST(SectionProperties, Uic60AgainstPublishedValues) {
  const rm::Profile p = rm::load_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml");
  const rm::SectionMesh m = mesh(p, 0.005);
  expect_valid(m, p);
  const rm::SectionProperties s = rm::section_properties(m);
  // DATA.md §2 (EN 13674-1): 76.70 cm² within 0.2 %, I 3038.3 / 512.3 cm⁴ within 0.5 %, centroid
  // 80.9 mm ± 0.1 mm above the foot; torsion constant from a 2D warping solve 2.0–2.3e-6 m⁴.
  EXPECT_NEAR(s.area, 76.70e-4, 0.002 * 76.70e-4);
  EXPECT_NEAR(s.I_yy, 3038.3e-8, 0.005 * 3038.3e-8);
  EXPECT_NEAR(s.I_zz, 512.3e-8, 0.005 * 512.3e-8);
  EXPECT_NEAR(s.centroid.y(), 80.9e-3, 0.1e-3);
  EXPECT_NEAR(s.centroid.x(), 0.0, 1e-12);
  EXPECT_GT(s.torsion_constant, 2.0e-6);
  EXPECT_LT(s.torsion_constant, 2.3e-6);
  // The mesh encloses the exact outline's area (Green's theorem on the segments) to the geometric error
  // of quadratic edges and the few straightened ones: 0.01 %.
  EXPECT_NEAR(s.area, p.area(), 1e-4 * p.area());
  std::printf("UIC60 (5 mm): kappa_y %.4f, kappa_z %.4f, shear centre (%.2e, %.2f) mm, centroid %.2f mm\n",
              s.kappa_y, s.kappa_z, 1e3 * s.shear_centre.x(), 1e3 * s.shear_centre.y(), 1e3 * s.centroid.y());
  // Mirror-symmetric: the shear centre on the axis y = 0 (round-off), and below the centroid, towards the
  // wide foot (whose lateral second moment exceeds the head's).
  EXPECT_NEAR(s.shear_centre.x(), 0.0, 1e-9);
  EXPECT_LT(s.shear_centre.y(), s.centroid.y());
  EXPECT_GT(s.shear_centre.y(), 0.0);
}

TEST(SectionMesh, MirrorSymmetricUic60) {
  const rm::Profile p = rm::load_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml");
  const rm::SectionMesh m = mesh(p, 0.01);
  expect_valid(m, p);
  // Every node has its mirror image y -> −y among the nodes (the half mesh was mirrored).
  for (Eigen::Index i = 0; i < m.node_count(); ++i) {
    bool found = false;
    for (Eigen::Index j = 0; j < m.node_count() && !found; ++j)
      found = m.nodes(j, 0) == -m.nodes(i, 0) && m.nodes(j, 1) == m.nodes(i, 1);
    EXPECT_TRUE(found) << i;
  }
  // Corners first: every quad corner index < corner_count, every mid-side node index >= it.
  for (Eigen::Index q = 0; q < m.quad_count(); ++q)
    for (int a = 0; a < 8; ++a) EXPECT_EQ(m.quads(q, a) < m.corner_count, a < 4);
  // The foot bottom is the flat z = 0 between y = ±73 mm (the bed's width).
  double width = 0.0;
  for (int k : rm::foot_bottom_edges(m))
    width += std::abs(m.nodes(m.boundary_edges(k, 2), 0) - m.nodes(m.boundary_edges(k, 0), 0));
  EXPECT_NEAR(width, 0.146, 1e-12);
}

TEST(SectionMesh, ContactRefinement) {
  const rm::Profile p = rm::load_profile(std::string(RAILMODAL_SOURCE_DIR) + "/mesher/profiles/uic60.toml");
  rm::SectionMeshOptions o;
  o.size = 0.012;
  o.contact_size = 0.002;
  o.contact_radius = 0.006;
  const rm::SectionMesh m = rm::mesh_section(p, o);
  expect_valid(m, p);
  // Outline edges at the crown top are at most about the contact size (gmsh's sizes are targets: 1.5x).
  for (Eigen::Index k = 0; k < m.boundary_edges.rows(); ++k) {
    const Eigen::RowVector2d a = m.nodes.row(m.boundary_edges(k, 0)), b = m.nodes.row(m.boundary_edges(k, 2));
    const Eigen::RowVector2d crown(0.0, 0.172);
    if (std::max((a - crown).norm(), (b - crown).norm()) < o.contact_radius) {
      EXPECT_LT((b - a).norm(), 1.5 * o.contact_size);
    }
  }
  EXPECT_GT(m.quad_count(), mesh(p, 0.012).quad_count());
}

TEST(SectionMesh, MeasuredPointList) {
  // The reference point set meshed as a measured profile: same properties as the segment profile.
  const std::string text = kHeader.substr(0, kHeader.find("units")) +
                           "units = \"mm\"\nsymmetry = \"none\"\n"
                           "points_file = \"/work/shared/reference/uic60_outline_mm.csv\"\n";
  const rm::Profile p = rm::parse_profile(text, "points");
  const rm::SectionMesh m = mesh(p, 0.008);
  expect_valid(m, p);
  const rm::SectionProperties s = rm::section_properties(m);
  EXPECT_NEAR(s.area, p.area(), 2e-4 * p.area());
  EXPECT_NEAR(s.I_yy, 3038.3e-8, 0.005 * 3038.3e-8);
  EXPECT_GT(s.torsion_constant, 2.0e-6);
  EXPECT_LT(s.torsion_constant, 2.3e-6);
}

TEST(SectionMesh, BadOptions) {
  const rm::Profile p = rectangle(0.06, 0.02);
  rm::SectionMeshOptions o;
  o.size = 0.0;
  EXPECT_THROW(rm::mesh_section(p, o), railmodal::InputError);
  o.size = 0.5;  // taller than the section
  EXPECT_THROW(rm::mesh_section(p, o), railmodal::InputError);
  o.size = 0.005;
  o.contact_size = 0.001;  // no radius
  EXPECT_THROW(rm::mesh_section(p, o), railmodal::InputError);
}
