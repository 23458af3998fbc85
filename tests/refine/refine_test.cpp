// Uniform refinement to 6-/10-node triangles on WALF (docs/ALGORITHMS.md §8, §12.10).
#include "core/refine/refine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/refine/high_order_io.h"
#include "core/shapes/generators.h"
#include "core/util/errors.h"

namespace remesh::refine {
namespace {

/// Max distance to the unit sphere, sampled on a barycentric grid inside every element.
double sampled_sphere_error(const HighOrderMesh& m) {
  double err = 0;
  const int n = 7;
  for (int e = 0; e < static_cast<int>(m.elements.size()); ++e)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3d l(static_cast<double>(n - i - j) / n, static_cast<double>(i) / n,
                                static_cast<double>(j) / n);
        err = std::max(err, std::abs(evaluate_element(m, e, l).x.norm() - 1.0));
      }
  return err;
}

TEST(ShapeFunctions, PartitionOfUnityAndNodalInterpolation) {
  for (int order : {1, 2, 3}) {
    const Eigen::Vector3d l(0.2, 0.3, 0.5);
    std::array<double, 10> n, d2, d3;
    const int count = shape_functions(order, l, n, d2, d3);
    double s = 0, s2 = 0, s3 = 0;
    for (int k = 0; k < count; ++k) s += n[k], s2 += d2[k], s3 += d3[k];
    EXPECT_NEAR(s, 1.0, 1e-14);
    EXPECT_NEAR(s2, 0.0, 1e-13);
    EXPECT_NEAR(s3, 0.0, 1e-13);
    // Finite-difference check of the derivatives.
    const double h = 1e-6;
    std::array<double, 10> np, nm, tmp2, tmp3;
    shape_functions(order, l + h * Eigen::Vector3d(-1, 1, 0), np, tmp2, tmp3);
    shape_functions(order, l - h * Eigen::Vector3d(-1, 1, 0), nm, tmp2, tmp3);
    for (int k = 0; k < count; ++k) EXPECT_NEAR((np[k] - nm[k]) / (2 * h), d2[k], 1e-7);
  }
}

TEST(Refine, ConformingNodesAndPositiveJacobians) {
  const TriMesh mesh = shapes::icosphere(2);
  for (int order : {2, 3}) {
    const HighOrderMesh m = refine_uniform(mesh, order, order + 1);
    const size_t per_edge = order - 1;
    EXPECT_EQ(m.nodes.size(), mesh.n_vertices() + per_edge * mesh.n_edges() +
                                  (order == 3 ? mesh.n_faces() : 0));
    EXPECT_EQ(m.elements.size(), mesh.n_faces());
    for (const auto& el : m.elements) EXPECT_EQ(el.size(), order == 2 ? 6u : 10u);
    EXPECT_GT(m.min_jacobian, 0.5) << "order " << order;
    // Every edge node is shared by exactly two elements (closed surface, conforming).
    std::vector<int> uses(m.nodes.size(), 0);
    for (const auto& el : m.elements)
      for (int k = 3; k < 3 + 3 * static_cast<int>(per_edge); ++k) ++uses[el[k]];
    for (size_t i = mesh.n_vertices(); i < mesh.n_vertices() + per_edge * mesh.n_edges(); ++i)
      EXPECT_EQ(uses[i], 2);
  }
}

TEST(Refine, DistanceToSphereConvergesInsideElements) {
  for (int order : {2, 3}) {
    std::vector<double> errs, hs;
    for (int level = 1; level <= 4; ++level) {
      const TriMesh mesh = shapes::icosphere(level);
      const HighOrderMesh m = refine_uniform(mesh, order, order + 1);
      EXPECT_GT(m.min_jacobian, 0.0);
      errs.push_back(sampled_sphere_error(m));
      hs.push_back(std::pow(0.5, level));
    }
    for (size_t k = 1; k < errs.size(); ++k) {
      const double rate = std::log2(errs[k - 1] / errs[k]);
      std::printf("order %d level %zu: max sampled distance %.3e, rate %.2f\n", order, k + 1,
                  errs[k], rate);
      if (k + 1 == errs.size()) {
        EXPECT_GE(rate, order == 2 ? 2.7 : 3.7) << "order " << order;
      }
    }
  }
}

TEST(HighOrderIo, MshAndVtuRoundTrip) {
  const TriMesh mesh = shapes::icosphere(1);
  for (int order : {1, 2, 3}) {
    const HighOrderMesh m = order == 1 ? linear_elements(mesh) : refine_uniform(mesh, order, 3);
    const std::string base = ::testing::TempDir() + "/refine_rt_" + std::to_string(order);
    write_msh(m, base + ".msh");
    write_vtu(m, base + ".vtu");
    for (const HighOrderMesh& r : {read_msh(base + ".msh"), read_vtu(base + ".vtu")}) {
      EXPECT_EQ(r.order, order);
      ASSERT_EQ(r.nodes.size(), m.nodes.size());
      ASSERT_EQ(r.elements, m.elements);
      for (size_t i = 0; i < m.nodes.size(); ++i) EXPECT_EQ(r.nodes[i], m.nodes[i]);
      HighOrderMesh rr = r;
      EXPECT_GT(min_scaled_jacobian(rr), 0.0);
    }
    // Structural checks of the text.
    std::ifstream in(base + ".msh");
    std::string l1, l2;
    std::getline(in, l1);
    std::getline(in, l2);
    EXPECT_EQ(l1, "$MeshFormat");
    EXPECT_EQ(l2, "4.1 0 8");
    const std::string msh = msh_string(m);
    EXPECT_NE(msh.find("\n2 1 " + std::to_string(gmsh_element_type(order)) + " "), std::string::npos);
    const std::string vtu = vtu_string(m);
    EXPECT_NE(vtu.find("<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n" +
                       std::to_string(vtk_cell_type(order)) + "\n"),
              std::string::npos);
  }
  EXPECT_EQ(gmsh_element_type(2), 9);
  EXPECT_EQ(gmsh_element_type(3), 21);
  EXPECT_EQ(vtk_cell_type(2), 22);
  EXPECT_EQ(vtk_cell_type(3), 69);
}

TEST(HighOrderIo, ReaderRejectsMalformedInput) {
  const std::string path = ::testing::TempDir() + "/bad.msh";
  std::ofstream(path) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  EXPECT_THROW(read_msh(path), InvalidInput);
  std::ofstream(path) << "<VTKFile></VTKFile>";
  EXPECT_THROW(read_vtu(path), InvalidInput);
}

}  // namespace
}  // namespace remesh::refine
