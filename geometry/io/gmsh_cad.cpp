#include "geometry/io/gmsh_cad.hpp"

#include "core/error.hpp"
#include "geometry/io/brep_surfaces.hpp"
#include "geometry/io/file_utilities.hpp"
#include "geometry/io/gmsh_session.hpp"
#include "geometry/io/isolated_reader.hpp"
#include "geometry/quadrature.hpp"

#include <gmsh.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <unistd.h>

namespace mortise {
namespace {

std::vector<NurbsPatch> surfaces_of(const MultiPatch& multipatch) {
  if (multipatch.parametric_dimension() == 2)
    return multipatch.patches;
  MORTISE_CHECK(multipatch.parametric_dimension() == 3,
                "CAD export needs surface or volume patches; the model has curves");
  const double size = model_size(multipatch);
  std::vector<NurbsPatch> surfaces;
  for (const PatchSide& s : free_sides(multipatch)) {
    NurbsPatch face = boundary(multipatch.patches[s.patch], s.side);
    if (measure(face, 4) > 1e-12 * size * size) // a collapsed face (a pole) is no CAD surface
      surfaces.push_back(std::move(face));
  }
  return surfaces;
}

} // namespace

int export_cad(const MultiPatch& multipatch, const std::string& path) {
  const std::string extension = file_extension(path);
  MORTISE_CHECK(extension == ".step" || extension == ".stp" || extension == ".brep",
                path << ": CAD export writes .step, .stp or .brep, not \"" << extension << "\"");
  const std::vector<NurbsPatch> surfaces = surfaces_of(multipatch);
  MORTISE_CHECK(!surfaces.empty(), path << ": the model has no surfaces to export");
  const GmshSession session;
  gmsh::model::add("mortise");
  for (const NurbsPatch& s : surfaces) {
    std::vector<int> points;
    for (int a = 0; a < s.n_control_points(); ++a)
      points.push_back(gmsh::model::occ::addPoint(
          s.control_points()(a, 0), s.control_points()(a, 1), s.control_points()(a, 2)));
    std::array<std::vector<double>, 2> knots;
    std::array<std::vector<int>, 2> multiplicities;
    for (int d = 0; d < 2; ++d)
      for (const double u : s.knot_vector(d).unique_knots()) {
        knots[d].push_back(u);
        multiplicities[d].push_back(s.knot_vector(d).multiplicity(u));
      }
    const std::vector<double> weights(s.weights().data(), s.weights().data() + s.weights().size());
    // Control points [P_u1v1, ..., P_unv1, P_u1v2, ...]: mortise's order, u fastest.
    gmsh::model::occ::addBSplineSurface(points, s.n_basis(0), -1, s.degree(0), s.degree(1), weights,
                                        knots[0], knots[1], multiplicities[0], multiplicities[1]);
  }
  gmsh::model::occ::synchronize();
  const std::string temporary = temporary_beside(path, extension);
  {
    const QuietStdout quiet;
    gmsh::write(temporary);
  }
  move_into_place(temporary, path);
  return static_cast<int>(surfaces.size());
}

namespace {

ImportedSurfaces import_cad_here(const std::string& path) {
  const GmshSession session;
  gmsh::model::add("import");
  gmsh::vectorpair entities;
  {
    const QuietStdout quiet;
    try {
      gmsh::model::occ::importShapes(path, entities);
    } catch (...) {
      throw Error(path + ": OpenCASCADE cannot read the file");
    }
  }
  MORTISE_CHECK(!entities.empty(), path << ": the file holds no shapes");
  gmsh::model::occ::synchronize();
  // a private temporary file (mkstemps: a fresh name, mode 0600), .brep for gmsh's writer
  std::string brep = (std::filesystem::temp_directory_path() / "mortise-XXXXXX.brep").string();
  const int fd = ::mkstemps(brep.data(), 5);
  MORTISE_CHECK(fd >= 0,
                path << ": cannot create a temporary file (" << std::strerror(errno) << ")");
  ::close(fd);
  {
    const QuietStdout quiet;
    gmsh::write(brep);
  }
  std::string text;
  try {
    text = read_text_file(brep);
  } catch (...) {
    std::remove(brep.c_str());
    throw;
  }
  std::remove(brep.c_str());
  BrepSurfaces parsed = parse_brep_surfaces(text, path);
  return {std::move(parsed.surfaces), std::move(parsed.skipped)};
}

} // namespace

ImportedSurfaces import_cad(const std::string& path) {
  const std::string extension = file_extension(path);
  MORTISE_CHECK(extension == ".step" || extension == ".stp" || extension == ".iges" ||
                    extension == ".igs" || extension == ".brep",
                path << ": CAD import reads .step, .stp, .iges, .igs or .brep, not \"" << extension
                     << "\"");
  check_input_file(path);
  // OpenCASCADE's readers in a child process: a damaged file cannot crash or hang mortise
  const std::string bytes = run_isolated(path, "OpenCASCADE", [&path] {
    const ImportedSurfaces read = import_cad_here(path);
    return serialize(read.surfaces, read.skipped);
  });
  ImportedSurfaces result;
  deserialize_patches(bytes, result.surfaces, result.skipped);
  return result;
}

} // namespace mortise
