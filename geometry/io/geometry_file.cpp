#include "geometry/io/geometry_file.hpp"

#include "core/error.hpp"
#include "geometry/io/file_utilities.hpp"
#include "geometry/io/gismo_xml.hpp"
#include "geometry/io/json_geometry.hpp"
#include "geometry/io/vtk_bezier.hpp"

#include <cstdio>

namespace mortise {

namespace {

MultiPatch read_as_written(const std::string& path) {
  const std::string extension = file_extension(path);
  if (extension == ".json")
    return read_geometry_json(path);
  if (extension == ".xml")
    return read_gismo_xml(path);
  throw Error(path + ": unknown geometry file type \"" + extension +
              "\"; expected .json (mortise) or .xml (G+Smo)");
}

} // namespace

MultiPatch read_geometry(const std::string& path, std::vector<std::string>* notes) {
  MultiPatch model = read_as_written(path);
  repair_geometry(model, path, notes);
  return model;
}

void repair_geometry(MultiPatch& model, const std::string& path, std::vector<std::string>* notes) {
  std::vector<std::string> said;
  for (const int p : reorient_left_handed(model))
    said.push_back(path + ": patch " + std::to_string(p) +
                   " is left-handed (det dX/dxi < 0): read with its direction w reversed, so "
                   "its w_min and w_max sides swap");
  const std::vector<Interface> seams = detect_interfaces(model, 1e-10 * model_size(model));
  for (const Interface& f : seams)
    said.push_back(path + ": patch " + std::to_string(f.first.patch) + " " +
                   side_name(f.first.side) + " and patch " + std::to_string(f.second.patch) + " " +
                   side_name(f.second.side) + " coincide: tied as an interface");
  model.interfaces.insert(model.interfaces.end(), seams.begin(), seams.end());
  if (notes)
    notes->insert(notes->end(), said.begin(), said.end());
}

void write_geometry(const MultiPatch& multipatch, const std::string& path) {
  const std::string extension = file_extension(path);
  if (extension == ".json")
    write_geometry_json(multipatch, path);
  else if (extension == ".xml")
    write_gismo_xml(multipatch, path);
  else if (extension == ".vtu") {
    write_bezier_vtu(multipatch, path);
    try {
      write_control_net_vtu(multipatch, control_net_path(path));
    } catch (const Error&) {
      std::remove(path.c_str()); // both files or none
      throw;
    }
  } else
    throw Error(path + ": unknown output file type \"" + extension +
                "\"; expected .json, .xml (G+Smo) or .vtu (VTK)");
}

} // namespace mortise
