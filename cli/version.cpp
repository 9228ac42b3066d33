#include "cli/version.hpp"

#include "analysis/linear_solver.hpp"
#include "geometry/io/gismo_xml.hpp"
#include "geometry/io/gmsh_session.hpp"
#include "geometry/io/json_reader.hpp"
#include "geometry/io/vtk_writer.hpp"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <omp.h>

namespace mortise {

/// mortise's version, the libraries it was built with, and the threads it would use.
std::string version_text() {
  return "mortise " MORTISE_VERSION "\n  Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +
         std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION) +
         ", VTK " + vtk_version() + ", gmsh " + gmsh_version() + ", " + linear_solver_libraries() +
         ", " + json::library_version() + ", " + xml_library_version() +
         ", CLI11 " CLI11_VERSION "\n  OpenMP threads: " + std::to_string(omp_get_max_threads());
}

} // namespace mortise
