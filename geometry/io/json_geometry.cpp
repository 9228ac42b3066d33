#include "geometry/io/json_geometry.hpp"

#include "core/error.hpp"
#include "geometry/io/file_utilities.hpp"
#include "geometry/io/json_reader.hpp"

#include <nlohmann/json.hpp>

#include <set>
#include <sstream>

namespace mortise {
namespace {

using json::array_at;
using json::Context;
using json::expect_keys;
using json::integer_at;
using json::Json;
using json::number_at;

constexpr int format_version = 1;

std::string type_name(const Json& j) {
  return j.type_name();
}

PatchSide patch_side_at(const Json& j, const Context& at) {
  expect_keys(j, at, {"patch", "side"}, {});
  PatchSide side;
  side.patch = integer_at(j["patch"], at["patch"]);
  if (!j["side"].is_string())
    at["side"].fail("expected a side name such as \"w_max\", got " + type_name(j["side"]));
  try {
    side.side = side_from_name(j["side"].get<std::string>());
  } catch (const Error& e) {
    at["side"].fail(e.what());
  }
  return side;
}

NurbsPatch patch_at(const Json& j, const Context& at, std::string& name) {
  expect_keys(j, at, {"degrees", "knots", "control_points"}, {"weights", "name"});
  if (j.contains("name")) {
    if (!j["name"].is_string())
      at["name"].fail("expected a string, got " + type_name(j["name"]));
    name = j["name"].get<std::string>();
  }
  const Json& degrees = array_at(j["degrees"], at["degrees"]);
  const Json& knots = array_at(j["knots"], at["knots"]);
  if (degrees.empty() || degrees.size() > 3)
    at["degrees"].fail("expected 1, 2 or 3 degrees (one per parametric direction), got " +
                       std::to_string(degrees.size()));
  if (knots.size() != degrees.size())
    at["knots"].fail("expected " + std::to_string(degrees.size()) +
                     " knot vectors (one per degree), got " + std::to_string(knots.size()));
  std::vector<KnotVector> knot_vectors;
  long n = 1;
  for (std::size_t d = 0; d < degrees.size(); ++d) {
    const int p = integer_at(degrees[d], at["degrees"][d]);
    std::vector<double> values;
    for (std::size_t i = 0; i < array_at(knots[d], at["knots"][d]).size(); ++i)
      values.push_back(number_at(knots[d][i], at["knots"][d][i]));
    try {
      knot_vectors.emplace_back(p, std::move(values));
    } catch (const Error& e) {
      at["knots"][d].fail(e.what());
    }
    n *= knot_vectors.back().n_basis();
  }
  const Json& points = array_at(j["control_points"], at["control_points"]);
  if (static_cast<long>(points.size()) != n)
    at["control_points"].fail("the degrees and knot vectors call for " + std::to_string(n) +
                              " control points, got " + std::to_string(points.size()));
  ControlNet net(n, 3);
  for (long a = 0; a < n; ++a) {
    const Json& point = array_at(points[a], at["control_points"][a]);
    if (point.size() != 3)
      at["control_points"][a].fail("expected 3 coordinates [x, y, z], got " +
                                   std::to_string(point.size()));
    for (int c = 0; c < 3; ++c)
      net(a, c) = number_at(point[c], at["control_points"][a][c]);
  }
  Eigen::VectorXd weights = Eigen::VectorXd::Ones(n);
  if (j.contains("weights")) {
    const Json& w = array_at(j["weights"], at["weights"]);
    if (static_cast<long>(w.size()) != n)
      at["weights"].fail("expected " + std::to_string(n) +
                         " weights (one per control point), got " + std::to_string(w.size()));
    for (long a = 0; a < n; ++a) {
      weights[a] = number_at(w[a], at["weights"][a]);
      if (!(weights[a] >= 1.0 / max_weight && weights[a] <= max_weight)) {
        std::ostringstream weight;
        weight << weights[a];
        at["weights"][a].fail("weight " + weight.str() +
                              (weights[a] > 0.0 ? " is out of range" : " is not positive") +
                              "; weights must lie in [1e-100, 1e100]");
      }
    }
  }
  try {
    return NurbsPatch(std::move(knot_vectors), std::move(net), std::move(weights));
  } catch (const Error& e) {
    at.fail(e.what());
  }
}

} // namespace

MultiPatch parse_geometry_json(const std::string& text, const std::string& source) {
  const Json root = json::parse(text, source);
  const Context top{source, ""};
  expect_keys(root, top, {"mortise_geometry", "patches"}, {"boundaries", "interfaces"});
  if (integer_at(root["mortise_geometry"], top["mortise_geometry"]) != format_version)
    top["mortise_geometry"].fail("unsupported format version; expected " +
                                 std::to_string(format_version));
  MultiPatch multipatch;
  const Json& patches = array_at(root["patches"], top["patches"]);
  if (patches.empty())
    top["patches"].fail("expected at least one patch");
  bool any_name = false;
  for (std::size_t i = 0; i < patches.size(); ++i) {
    std::string name;
    multipatch.patches.push_back(patch_at(patches[i], top["patches"][i], name));
    multipatch.patch_names.push_back(name);
    any_name = any_name || !name.empty();
  }
  if (!any_name)
    multipatch.patch_names.clear();
  const int dim = multipatch.patches[0].parametric_dimension();
  for (std::size_t i = 1; i < patches.size(); ++i)
    if (multipatch.patches[i].parametric_dimension() != dim)
      top["patches"][i].fail("has " + std::to_string(multipatch.patches[i].parametric_dimension()) +
                             " parametric directions; patch 0 has " + std::to_string(dim));
  const int n_patches = static_cast<int>(multipatch.patches.size());
  auto check_side = [&](const PatchSide& s, const Context& at) {
    if (s.patch < 0 || s.patch >= n_patches)
      at["patch"].fail("no patch " + std::to_string(s.patch) + "; the file has patches 0.." +
                       std::to_string(n_patches - 1));
    if (side_direction(s.side) >= dim)
      at["side"].fail("side " + side_name(s.side) + " does not exist on a patch with " +
                      std::to_string(dim) + " parametric directions");
  };
  if (root.contains("boundaries")) {
    const Json& boundaries = root["boundaries"];
    if (!boundaries.is_object())
      top["boundaries"].fail("expected an object of named side lists, got " +
                             type_name(boundaries));
    for (const auto& [name, sides] : boundaries.items()) {
      const Context at = top["boundaries"][name];
      for (std::size_t i = 0; i < array_at(sides, at).size(); ++i) {
        const PatchSide s = patch_side_at(sides[i], at[i]);
        check_side(s, at[i]);
        multipatch.boundaries[name].push_back(s);
      }
    }
  }
  const double tolerance = 1e-10 * model_size(multipatch);
  bool detect = false;
  if (root.contains("interfaces")) {
    const Json& interfaces = root["interfaces"];
    if (interfaces.is_string() && interfaces.get<std::string>() == "detect") {
      detect = true;
    } else {
      array_at(interfaces, top["interfaces"]);
      for (std::size_t i = 0; i < interfaces.size(); ++i) {
        const Context at = top["interfaces"][i];
        expect_keys(interfaces[i], at, {"first", "second"}, {"direction_map", "orientation"});
        Interface f;
        f.first = patch_side_at(interfaces[i]["first"], at["first"]);
        f.second = patch_side_at(interfaces[i]["second"], at["second"]);
        check_side(f.first, at["first"]);
        check_side(f.second, at["second"]);
        if (interfaces[i].contains("direction_map")) {
          const Json& map = array_at(interfaces[i]["direction_map"], at["direction_map"]);
          if (static_cast<int>(map.size()) != dim)
            at["direction_map"].fail("expected " + std::to_string(dim) + " entries");
          for (int d = 0; d < dim; ++d)
            f.direction_map[d] = integer_at(map[d], at["direction_map"][d]);
        }
        if (interfaces[i].contains("orientation")) {
          const Json& orientation = array_at(interfaces[i]["orientation"], at["orientation"]);
          if (static_cast<int>(orientation.size()) != dim)
            at["orientation"].fail("expected " + std::to_string(dim) + " entries");
          for (int d = 0; d < dim; ++d) {
            if (!orientation[d].is_boolean())
              at["orientation"][d].fail("expected true or false, got " + type_name(orientation[d]));
            f.orientation[d] = orientation[d].get<bool>();
          }
        }
        if (!is_conforming(multipatch, f, tolerance))
          at.fail("the sides do not conform: their control points, weights or knots differ under "
                  "this direction map and orientation");
        multipatch.interfaces.push_back(f);
      }
    }
  }
  if (detect)
    multipatch.interfaces = detect_interfaces(multipatch, tolerance);
  return multipatch;
}

MultiPatch read_geometry_json(const std::string& path) {
  return parse_geometry_json(read_text_file(path), path);
}

std::string geometry_to_json(const MultiPatch& multipatch) {
  // Written by hand around nlohmann's compact dump of each leaf, so that the file reads well:
  // one control point per line, keys in a fixed order.
  std::ostringstream out;
  out << "{\n \"mortise_geometry\": " << format_version << ",\n \"patches\": [\n";
  for (std::size_t i = 0; i < multipatch.patches.size(); ++i) {
    const NurbsPatch& patch = multipatch.patches[i];
    out << "  {\n";
    if (!multipatch.patch_names.empty() && !multipatch.patch_names[i].empty())
      out << "   \"name\": " << Json(multipatch.patch_names[i]).dump() << ",\n";
    Json degrees = Json::array();
    Json knots = Json::array();
    for (const KnotVector& kv : patch.knot_vectors()) {
      degrees.push_back(kv.degree());
      knots.push_back(std::vector<double>(kv.knots().begin(), kv.knots().end()));
    }
    out << "   \"degrees\": " << degrees.dump() << ",\n";
    out << "   \"knots\": " << knots.dump() << ",\n";
    out << "   \"control_points\": [\n";
    for (int a = 0; a < patch.n_control_points(); ++a)
      out << "    "
          << Json{patch.control_points()(a, 0), patch.control_points()(a, 1),
                  patch.control_points()(a, 2)}
                 .dump()
          << (a + 1 < patch.n_control_points() ? ",\n" : "\n");
    out << "   ]";
    if (patch.is_rational() || patch.weights()[0] != 1.0)
      out << ",\n   \"weights\": "
          << Json(std::vector<double>(patch.weights().data(),
                                      patch.weights().data() + patch.weights().size()))
                 .dump();
    out << "\n  }" << (i + 1 < multipatch.patches.size() ? ",\n" : "\n");
  }
  out << " ]";
  auto side_json = [](const PatchSide& s) {
    Json j = Json::object();
    j["patch"] = s.patch;
    j["side"] = side_name(s.side);
    return j;
  };
  if (!multipatch.boundaries.empty()) {
    out << ",\n \"boundaries\": {\n";
    std::size_t k = 0;
    for (const auto& [name, sides] : multipatch.boundaries) {
      Json list = Json::array();
      for (const PatchSide& s : sides)
        list.push_back(side_json(s));
      out << "  " << Json(name).dump() << ": " << list.dump()
          << (++k < multipatch.boundaries.size() ? ",\n" : "\n");
    }
    out << " }";
  }
  if (!multipatch.interfaces.empty()) {
    const int dim = multipatch.parametric_dimension();
    out << ",\n \"interfaces\": [\n";
    for (std::size_t i = 0; i < multipatch.interfaces.size(); ++i) {
      const Interface& f = multipatch.interfaces[i];
      Json j = Json::object();
      j["first"] = side_json(f.first);
      j["second"] = side_json(f.second);
      j["direction_map"] = std::vector<int>(f.direction_map.begin(), f.direction_map.begin() + dim);
      j["orientation"] = std::vector<bool>(f.orientation.begin(), f.orientation.begin() + dim);
      out << "  " << j.dump() << (i + 1 < multipatch.interfaces.size() ? ",\n" : "\n");
    }
    out << " ]";
  }
  out << "\n}\n";
  return out.str();
}

void write_geometry_json(const MultiPatch& multipatch, const std::string& path) {
  write_text_file_atomically(path, geometry_to_json(multipatch));
}

} // namespace mortise
