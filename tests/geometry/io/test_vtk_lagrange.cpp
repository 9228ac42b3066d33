// The Lagrange .vtu read back by VTK; VTK's Lagrange cells evaluate to mortise's element maps.
#include "geometry/constructors.hpp"
#include "geometry/io/vtk_lagrange.hpp"
#include "geometry/refinement.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>
#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <filesystem>
#include <fstream>
#include <random>

using namespace mortise;

namespace {

vtkUnstructuredGrid* read(vtkXMLUnstructuredGridReader* reader, const std::string& path) {
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

} // namespace

TEST(VtkLagrange, CellsEvaluateToTheElementMaps) {
  MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  for (int d = 0; d < 3; ++d)
    shell.patches[0] = refine_uniformly(shell.patches[0], d, 2);
  const std::string path =
      (std::filesystem::temp_directory_path() / "mortise_test_lagrange.vtu").string();
  std::mt19937 rng(70);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int p = 1; p <= 4; ++p) {
    const LagrangeMesh mesh = to_lagrange(shell, {p, NodePlacement::equispaced, false, ""});
    write_lagrange_vtu(mesh, path);
    { // the file version other readers accept (the hexahedra then in VTK's old point order)
      std::ifstream in(path);
      std::string head(200, '\0');
      in.read(head.data(), 200);
      EXPECT_NE(head.find("version=\"1.0\""), std::string::npos) << head;
    }
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    vtkUnstructuredGrid* grid = read(reader, path);
    ASSERT_EQ(grid->GetNumberOfCells(), mesh.n_elements());
    ASSERT_EQ(grid->GetNumberOfPoints(), mesh.n_nodes());
    std::vector<double> weights(mesh.nodes_per_element());
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
      ASSERT_EQ(grid->GetCellType(c), VTK_LAGRANGE_HEXAHEDRON);
      vtkCell* cell = grid->GetCell(c);
      ASSERT_EQ(cell->GetNumberOfPoints(), mesh.nodes_per_element());
      for (int q = 0; q < 4; ++q) {
        double pcoords[3] = {unit(rng), unit(rng), unit(rng)};
        double x[3];
        int sub_id = 0;
        cell->EvaluateLocation(sub_id, pcoords, x, weights.data());
        const Eigen::Vector3d expected =
            lagrange_point(mesh, static_cast<int>(c), {pcoords[0], pcoords[1], pcoords[2]});
        EXPECT_LT((Eigen::Vector3d(x[0], x[1], x[2]) - expected).norm(), test::round_off)
            << "p = " << p << " cell " << c;
      }
    }
    // Boundary quadrilaterals: one cell per quad, evaluated by VTK at their corners.
    const std::string bpath = boundary_path(path);
    write_lagrange_boundary_vtu(mesh, bpath);
    vtkNew<vtkXMLUnstructuredGridReader> breader;
    vtkUnstructuredGrid* bgrid = read(breader, bpath);
    int n_quads = 0;
    for (const auto& [name, quads] : mesh.boundaries)
      n_quads += quads.size();
    ASSERT_EQ(bgrid->GetNumberOfCells(), n_quads);
    EXPECT_EQ(bgrid->GetCellType(0), VTK_LAGRANGE_QUADRILATERAL);
    vtkCell* quad = bgrid->GetCell(0);
    double corner[3] = {1.0, 1.0, 0.0}, x[3];
    int sub_id = 0;
    quad->EvaluateLocation(sub_id, corner, x, weights.data());
    const BoundaryQuads& first = mesh.boundaries.begin()->second;
    const Eigen::Vector3d expected = mesh.nodes.row(first.connectivity[mesh.nodes_per_face() - 1]);
    EXPECT_LT((Eigen::Vector3d(x[0], x[1], x[2]) - expected).norm(), test::round_off);
    std::filesystem::remove(path);
    std::filesystem::remove(bpath);
  }
}
