// The .vtu of the exact geometry read back by VTK's own reader, and evaluated by VTK's Bezier
// cells.
#include "geometry/bezier_extraction.hpp"
#include "geometry/constructors.hpp"
#include "geometry/io/vtk_bezier.hpp"
#include "geometry/refinement.hpp"
#include "support/random_patches.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>
#include <vtkBezierCurve.h>
#include <vtkBezierHexahedron.h>
#include <vtkBezierQuadrilateral.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <filesystem>

using namespace mortise;

namespace {

std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mortise_test_" + name)).string();
}

/// Reads `path` and checks every cell: its type, its point count, and points evaluated by VTK's
/// rational Bezier cell at random parametric points against mortise's evaluation.
void check_vtu(const MultiPatch& model, const std::string& path, int expected_type) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_EQ(grid->GetNumberOfCells(), model.n_elements());
  vtkDataArray* degrees = grid->GetCellData()->GetArray("HigherOrderDegrees");
  vtkDataArray* patch_ids = grid->GetCellData()->GetArray("patch");
  vtkDataArray* element_ids = grid->GetCellData()->GetArray("element");
  ASSERT_NE(degrees, nullptr);
  ASSERT_NE(patch_ids, nullptr);
  ASSERT_NE(grid->GetPointData()->GetRationalWeights(), nullptr);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int dim = model.parametric_dimension();
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    ASSERT_EQ(grid->GetCellType(c), expected_type);
    const int p = static_cast<int>(patch_ids->GetTuple1(c));
    const int e = static_cast<int>(element_ids->GetTuple1(c));
    const NurbsPatch& patch = model.patches[p];
    const BezierExtraction extraction = bezier_extraction(patch);
    const std::array<int, 3> index = extraction.element_index(e);
    vtkCell* cell = grid->GetCell(c);
    int n_expected = 1;
    for (int d = 0; d < dim; ++d)
      n_expected *= patch.degree(d) + 1;
    ASSERT_EQ(cell->GetNumberOfPoints(), n_expected);
    double order[3];
    degrees->GetTuple(c, order);
    std::vector<double> weights(n_expected);
    if (auto* hex = vtkBezierHexahedron::SafeDownCast(cell)) {
      hex->SetOrder(int(order[0]), int(order[1]), int(order[2]));
      hex->SetRationalWeightsFromPointData(grid->GetPointData(), n_expected);
    } else if (auto* quad = vtkBezierQuadrilateral::SafeDownCast(cell)) {
      quad->SetOrder(int(order[0]), int(order[1]));
      quad->SetRationalWeightsFromPointData(grid->GetPointData(), n_expected);
    } else if (auto* curve = vtkBezierCurve::SafeDownCast(cell)) {
      curve->SetRationalWeightsFromPointData(grid->GetPointData(), n_expected);
    } else {
      FAIL() << "unexpected cell class " << cell->GetClassName();
    }
    for (int q = 0; q < 5; ++q) {
      double pcoords[3] = {unit(rng), dim > 1 ? unit(rng) : 0.0, dim > 2 ? unit(rng) : 0.0};
      double x[3];
      int sub_id = 0;
      cell->EvaluateLocation(sub_id, pcoords, x, weights.data());
      ParametricPoint xi{0, 0, 0};
      for (int d = 0; d < dim; ++d) {
        const std::vector<double>& b = extraction.directions[d].breakpoints;
        xi[d] = b[index[d]] + pcoords[d] * (b[index[d] + 1] - b[index[d]]);
      }
      const Eigen::Vector3d expected = evaluate(patch, xi);
      EXPECT_LT((Eigen::Vector3d(x[0], x[1], x[2]) - expected).norm(), test::vtk_evaluation)
          << "cell " << c << " at " << pcoords[0] << " " << pcoords[1] << " " << pcoords[2];
    }
  }
}

} // namespace

TEST(VtkBezier, SphericalShellVolumeCells) {
  MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  NurbsPatch& patch = shell.patches[0];
  patch = refine(patch, 0, 1, uniform_split_knots(patch.knot_vector(0), 3));
  patch = refine(patch, 1, 2, uniform_split_knots(patch.knot_vector(1), 2));
  patch = refine_uniformly(patch, 2, 2);
  const std::string path = temporary_path("shell.vtu");
  write_bezier_vtu(shell, path);
  check_vtu(shell, path, VTK_BEZIER_HEXAHEDRON);
  std::filesystem::remove(path);
}

TEST(VtkBezier, RandomPatchesAllDimensions) {
  std::mt19937 rng(50);
  const int types[] = {VTK_BEZIER_CURVE, VTK_BEZIER_QUADRILATERAL, VTK_BEZIER_HEXAHEDRON};
  for (int dim = 1; dim <= 3; ++dim) {
    MultiPatch model;
    model.patches = {test::random_patch(rng, dim), test::random_patch(rng, dim)};
    const std::string path = temporary_path("random" + std::to_string(dim) + ".vtu");
    write_bezier_vtu(model, path);
    check_vtu(model, path, types[dim - 1]);
    std::filesystem::remove(path);
  }
}

TEST(VtkBezier, OuterSurfaceOfTheShellStaysASphere) {
  const MultiPatch shell = spherical_shell_octant({0, 0, 0}, 0.8, 1.0);
  MultiPatch surface;
  surface.patches = {boundary(shell.patches[0], Side::w_max)};
  const std::string path = temporary_path("sphere.vtu");
  write_bezier_vtu(surface, path);
  check_vtu(surface, path, VTK_BEZIER_QUADRILATERAL);
  std::filesystem::remove(path);
}

TEST(VtkBezier, ControlNet) {
  const MultiPatch block = box({0, 0, 0}, {1, 2, 3});
  const std::string path = temporary_path("net.vtu");
  write_control_net_vtu(block, path);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 8);
  EXPECT_EQ(reader->GetOutput()->GetNumberOfCells(), 12); // the edges of the box
  EXPECT_EQ(control_net_path("/a/b/out.vtu"), "/a/b/out.net.vtu");
  std::filesystem::remove(path);
}
