#include "geometry/io/gismo_xml.hpp"

#include "core/error.hpp"
#include "geometry/io/file_utilities.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace mortise {
namespace {

struct XmlContext {
  const std::string& source;
  const std::string& text;
  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& what) const {
    std::string where = source;
    if (node)
      where += ": <" + std::string(node.name()) + "> at " +
               line_and_column(text, static_cast<std::size_t>(node.offset_debug()));
    throw Error(where + ": " + what);
  }
};

std::vector<double> numbers_in(const pugi::xml_node& node, const XmlContext& at) {
  std::vector<double> values;
  const std::string content = node.child_value();
  const char* p = content.data();
  const char* end = p + content.size();
  while (p < end) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p)))
      ++p;
    if (p == end)
      break;
    double value = 0.0;
    const auto [next, error] = std::from_chars(p, end, value);
    if (error != std::errc()) {
      std::string token(p, std::find_if(p, end, [](char c) {
                          return std::isspace(static_cast<unsigned char>(c));
                        }));
      at.fail(node, "expected a number, got \"" + token + "\"");
    }
    values.push_back(value);
    p = next;
  }
  return values;
}

std::vector<int> integers_in(const pugi::xml_node& node, const XmlContext& at) {
  std::vector<int> result;
  for (const double v : numbers_in(node, at)) {
    // (the range first: casting a double beyond int is undefined; found by fuzz_gismo_xml)
    if (!(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()) ||
        v != static_cast<int>(v))
      at.fail(node, "expected an integer, got " + std::to_string(v));
    result.push_back(static_cast<int>(v));
  }
  return result;
}

KnotVector knot_vector_in(const pugi::xml_node& basis, const XmlContext& at) {
  if (std::strcmp(basis.attribute("type").value(), "BSplineBasis") != 0)
    at.fail(basis, std::string("expected a BSplineBasis, got type \"") +
                       basis.attribute("type").value() + "\"");
  const pugi::xml_node kv = basis.child("KnotVector");
  if (!kv)
    at.fail(basis, "missing <KnotVector>");
  if (!kv.attribute("degree"))
    at.fail(kv, "missing attribute \"degree\"");
  try {
    return KnotVector(kv.attribute("degree").as_int(-1), numbers_in(kv, at));
  } catch (const Error& e) {
    at.fail(kv, e.what());
  }
}

/// The B-spline basis element (BSplineBasis or TensorBSplineBasisN) -> its knot vectors.
std::vector<KnotVector> bspline_basis_in(const pugi::xml_node& basis, int dim,
                                         const XmlContext& at) {
  if (dim == 1)
    return {knot_vector_in(basis, at)};
  const std::string expected = "TensorBSplineBasis" + std::to_string(dim);
  if (basis.attribute("type").value() != expected)
    at.fail(basis, "expected a basis of type " + expected + ", got \"" +
                       basis.attribute("type").value() + "\"");
  std::vector<KnotVector> knots(dim);
  std::vector<bool> seen(dim, false);
  int next = 0;
  for (const pugi::xml_node& child : basis.children("Basis")) {
    const int index = child.attribute("index") ? child.attribute("index").as_int(-1) : next;
    if (index < 0 || index >= dim || seen[index])
      at.fail(child, "basis index " + std::to_string(index) + " is out of range 0.." +
                         std::to_string(dim - 1) + " or repeated");
    knots[index] = knot_vector_in(child, at);
    seen[index] = true;
    ++next;
  }
  for (int d = 0; d < dim; ++d)
    if (!seen[d])
      at.fail(basis, "missing the basis of direction " + std::to_string(d));
  return knots;
}

NurbsPatch geometry_in(const pugi::xml_node& geometry, const XmlContext& at) {
  const std::string type = geometry.attribute("type").value();
  static const std::map<std::string, std::pair<int, bool>> types = {
      {"BSpline", {1, false}},     {"Nurbs", {1, true}},           {"TensorBSpline2", {2, false}},
      {"TensorNurbs2", {2, true}}, {"TensorBSpline3", {3, false}}, {"TensorNurbs3", {3, true}}};
  const auto found = types.find(type);
  if (found == types.end())
    at.fail(geometry, "unsupported geometry type \"" + type +
                          "\"; expected BSpline, Nurbs, TensorBSpline2, TensorNurbs2, "
                          "TensorBSpline3 or TensorNurbs3");
  const auto [dim, rational] = found->second;
  const pugi::xml_node basis = geometry.child("Basis");
  if (!basis)
    at.fail(geometry, "missing <Basis>");
  std::vector<KnotVector> knots;
  std::vector<double> weights;
  if (rational) {
    const std::string expected = dim == 1 ? "NurbsBasis" : "TensorNurbsBasis" + std::to_string(dim);
    if (basis.attribute("type").value() != expected)
      at.fail(basis, "expected a basis of type " + expected + ", got \"" +
                         basis.attribute("type").value() + "\"");
    if (!basis.child("Basis"))
      at.fail(basis, "missing the B-spline <Basis> inside the NURBS basis");
    knots = bspline_basis_in(basis.child("Basis"), dim, at);
    if (!basis.child("weights"))
      at.fail(basis, "missing <weights>");
    weights = numbers_in(basis.child("weights"), at);
  } else {
    knots = bspline_basis_in(basis, dim, at);
  }
  long n = 1;
  for (const KnotVector& kv : knots)
    n *= kv.n_basis();
  const pugi::xml_node coefs = geometry.child("coefs");
  if (!coefs)
    at.fail(geometry, "missing <coefs>");
  const int geo_dim = coefs.attribute("geoDim") ? coefs.attribute("geoDim").as_int(0) : 3;
  if (geo_dim < 1 || geo_dim > 3)
    at.fail(coefs, "geoDim " + std::to_string(geo_dim) + " is not 1, 2 or 3");
  const std::vector<double> values = numbers_in(coefs, at);
  if (static_cast<long>(values.size()) != n * geo_dim)
    at.fail(coefs, "the basis calls for " + std::to_string(n) + " control points of " +
                       std::to_string(geo_dim) + " coordinates (" + std::to_string(n * geo_dim) +
                       " numbers), got " + std::to_string(values.size()) + " numbers");
  ControlNet points = ControlNet::Zero(n, 3);
  for (long a = 0; a < n; ++a)
    for (int c = 0; c < geo_dim; ++c)
      points(a, c) = values[a * geo_dim + c];
  Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  if (rational) {
    if (static_cast<long>(weights.size()) != n)
      at.fail(basis.child("weights"),
              "expected " + std::to_string(n) + " weights, got " + std::to_string(weights.size()));
    for (long a = 0; a < n; ++a) {
      if (!(weights[a] >= 1.0 / max_weight && weights[a] <= max_weight)) {
        std::ostringstream weight;
        weight << weights[a];
        at.fail(basis.child("weights"), "weight " + std::to_string(a) + " is " + weight.str() +
                                            "; expected a number in [1e-100, 1e100]");
      }
      w[a] = weights[a];
    }
  }
  try {
    return NurbsPatch(std::move(knots), std::move(points), std::move(w));
  } catch (const Error& e) {
    at.fail(geometry, e.what());
  }
}

std::string xml_escape(const std::string& text) {
  std::string escaped;
  for (const char c : text) {
    switch (c) {
    case '&':
      escaped += "&amp;";
      break;
    case '<':
      escaped += "&lt;";
      break;
    case '>':
      escaped += "&gt;";
      break;
    case '"':
      escaped += "&quot;";
      break;
    default:
      escaped += c;
    }
  }
  return escaped;
}

} // namespace

MultiPatch parse_gismo_xml(const std::string& text, const std::string& source) {
  const XmlContext at{source, text};
  pugi::xml_document document;
  const pugi::xml_parse_result parsed = document.load_buffer(text.data(), text.size());
  if (!parsed)
    throw Error(source + ": malformed XML at " +
                line_and_column(text, static_cast<std::size_t>(parsed.offset)) + ": " +
                parsed.description());
  const pugi::xml_node root = document.child("xml");
  if (!root)
    throw Error(source + ": not a G+Smo file: expected the root element <xml>");

  std::vector<NurbsPatch> geometries;
  std::vector<int> ids;
  for (const pugi::xml_node& g : root.children("Geometry")) {
    geometries.push_back(geometry_in(g, at));
    ids.push_back(g.attribute("id") ? g.attribute("id").as_int() : static_cast<int>(ids.size()));
  }
  if (geometries.empty())
    throw Error(source + ": no <Geometry> elements");

  MultiPatch multipatch;
  const pugi::xml_node mp = root.child("MultiPatch");
  if (!mp) {
    multipatch.patches = std::move(geometries);
    check_multipatch(multipatch, 1e-10 * model_size(multipatch));
    return multipatch;
  }
  // Patches of the multipatch, by Geometry id.
  const pugi::xml_node patches = mp.child("patches");
  if (!patches)
    at.fail(mp, "missing <patches>");
  std::vector<int> patch_ids = integers_in(patches, at);
  const std::string range_type = patches.attribute("type").value();
  if (range_type == "id_range") {
    if (patch_ids.size() != 2 || patch_ids[1] < patch_ids[0])
      at.fail(patches, "an id_range needs two increasing ids");
    const int first = patch_ids[0];
    const int last = patch_ids[1];
    patch_ids.clear();
    for (int id = first; id <= last; ++id)
      patch_ids.push_back(id);
  } else if (range_type != "id_index" && !range_type.empty()) {
    at.fail(patches, "unknown patches type \"" + range_type + "\"; expected id_range or id_index");
  }
  std::map<int, int> index_of_id;
  for (const int id : patch_ids) {
    const auto matches = std::count(ids.begin(), ids.end(), id);
    if (matches != 1)
      at.fail(patches, "Geometry id " + std::to_string(id) +
                           (matches == 0 ? " does not exist" : " is not unique"));
    index_of_id[id] = static_cast<int>(multipatch.patches.size());
    multipatch.patches.push_back(geometries[std::find(ids.begin(), ids.end(), id) - ids.begin()]);
  }
  const int dim = multipatch.parametric_dimension();
  auto patch_side = [&](const pugi::xml_node& node, int id, int side) {
    if (!index_of_id.count(id))
      at.fail(node, "patch id " + std::to_string(id) + " is not in the multipatch");
    if (side < 1 || side > 2 * dim)
      at.fail(node,
              "side " + std::to_string(side) + " is out of range 1.." + std::to_string(2 * dim));
    return PatchSide{index_of_id[id], static_cast<Side>(side)};
  };
  const double tolerance = 1e-10 * model_size(multipatch);
  for (const pugi::xml_node& node : mp.children("interfaces")) {
    const std::vector<int> v = integers_in(node, at);
    const std::size_t per = 4 + 2 * dim;
    if (v.size() % per != 0)
      at.fail(node, "expected groups of " + std::to_string(per) +
                        " integers (patch side patch side, direction map, orientation), got " +
                        std::to_string(v.size()) + " integers");
    for (std::size_t k = 0; k < v.size(); k += per) {
      Interface f;
      f.first = patch_side(node, v[k], v[k + 1]);
      f.second = patch_side(node, v[k + 2], v[k + 3]);
      for (int d = 0; d < dim; ++d) {
        f.direction_map[d] = v[k + 4 + d];
        f.orientation[d] = v[k + 4 + dim + d] != 0;
      }
      if (!is_conforming(multipatch, f, tolerance))
        at.fail(node, "interface " + std::to_string(k / per) + " (patch " + std::to_string(v[k]) +
                          " side " + std::to_string(v[k + 1]) + " with patch " +
                          std::to_string(v[k + 2]) + " side " + std::to_string(v[k + 3]) +
                          ") is not conforming");
      multipatch.interfaces.push_back(f);
    }
  }
  for (const pugi::xml_node& node : mp.children("boundary")) {
    const std::vector<int> v = integers_in(node, at);
    if (v.size() % 2 != 0)
      at.fail(node, "expected pairs of integers (patch side), got " + std::to_string(v.size()));
    std::vector<PatchSide> sides;
    for (std::size_t k = 0; k < v.size(); k += 2)
      sides.push_back(patch_side(node, v[k], v[k + 1]));
    const std::string name = node.attribute("name").value();
    if (name.empty()) {
      std::vector<PatchSide> free = free_sides(multipatch);
      auto order = [](const PatchSide& a, const PatchSide& b) {
        return std::make_pair(a.patch, a.side) < std::make_pair(b.patch, b.side);
      };
      std::vector<PatchSide> listed = sides;
      std::sort(free.begin(), free.end(), order);
      std::sort(listed.begin(), listed.end(), order);
      if (listed == free)
        continue; // implied by the interfaces
    }
    auto& set = multipatch.boundaries[name.empty() ? "boundary" : name];
    set.insert(set.end(), sides.begin(), sides.end());
  }
  return multipatch;
}

MultiPatch read_gismo_xml(const std::string& path) {
  return parse_gismo_xml(read_text_file(path), path);
}

std::string gismo_xml(const MultiPatch& multipatch) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<xml>\n";
  const int n = static_cast<int>(multipatch.patches.size());
  const int dim = multipatch.parametric_dimension();
  for (int i = 0; i < n; ++i) {
    const NurbsPatch& patch = multipatch.patches[i];
    const bool rational = patch.is_rational() || patch.weights()[0] != 1.0;
    const std::string suffix = dim == 1 ? "" : std::to_string(dim);
    const std::string geometry_type = dim == 1
                                          ? (rational ? "Nurbs" : "BSpline")
                                          : (rational ? "TensorNurbs" : "TensorBSpline") + suffix;
    out << " <Geometry type=\"" << geometry_type << "\" id=\"" << i << "\">\n";
    std::string indent = "  ";
    if (rational) {
      out << indent << "<Basis type=\"" << (dim == 1 ? "NurbsBasis" : "TensorNurbsBasis" + suffix)
          << "\">\n";
      indent += " ";
    }
    if (dim > 1)
      out << indent << "<Basis type=\"TensorBSplineBasis" << suffix << "\">\n";
    for (int d = 0; d < dim; ++d) {
      const KnotVector& kv = patch.knot_vector(d);
      out << indent << (dim > 1 ? " " : "") << "<Basis type=\"BSplineBasis\" index=\"" << d
          << "\"><KnotVector degree=\"" << kv.degree() << "\">";
      for (int k = 0; k < kv.size(); ++k)
        out << (k ? " " : "") << kv[k];
      out << "</KnotVector></Basis>\n";
    }
    if (dim > 1)
      out << indent << "</Basis>\n";
    if (rational) {
      out << indent << "<weights>";
      for (int a = 0; a < patch.n_control_points(); ++a)
        out << (a ? " " : "") << patch.weights()[a];
      out << "</weights>\n  </Basis>\n";
    }
    out << "  <coefs geoDim=\"3\">\n";
    for (int a = 0; a < patch.n_control_points(); ++a)
      out << "   " << patch.control_points()(a, 0) << " " << patch.control_points()(a, 1) << " "
          << patch.control_points()(a, 2) << "\n";
    out << "  </coefs>\n </Geometry>\n";
  }
  out << " <MultiPatch parDim=\"" << dim << "\" id=\"" << n << "\">\n";
  out << "  <patches type=\"id_range\">0 " << n - 1 << "</patches>\n";
  if (!multipatch.interfaces.empty()) {
    out << "  <interfaces>\n";
    for (const Interface& f : multipatch.interfaces) {
      out << "   " << f.first.patch << " " << static_cast<int>(f.first.side) << " "
          << f.second.patch << " " << static_cast<int>(f.second.side);
      for (int d = 0; d < dim; ++d)
        out << " " << f.direction_map[d];
      for (int d = 0; d < dim; ++d)
        out << " " << (f.orientation[d] ? 1 : 0);
      out << "\n";
    }
    out << "  </interfaces>\n";
  }
  auto write_sides = [&](const std::vector<PatchSide>& sides) {
    for (const PatchSide& s : sides)
      out << " " << s.patch << " " << static_cast<int>(s.side);
  };
  const auto unnamed = multipatch.boundaries.find("boundary");
  out << "  <boundary>";
  write_sides(unnamed != multipatch.boundaries.end() ? unnamed->second : free_sides(multipatch));
  out << " </boundary>\n";
  for (const auto& [name, sides] : multipatch.boundaries) {
    if (name == "boundary")
      continue;
    out << "  <boundary name=\"" << xml_escape(name) << "\">";
    write_sides(sides);
    out << " </boundary>\n";
  }
  out << " </MultiPatch>\n</xml>\n";
  return out.str();
}

void write_gismo_xml(const MultiPatch& multipatch, const std::string& path) {
  write_text_file_atomically(path, gismo_xml(multipatch));
}

std::string xml_library_version() {
  return "pugixml " + std::to_string(PUGIXML_VERSION / 1000) + "." +
         std::to_string(PUGIXML_VERSION % 1000 / 10);
}

} // namespace mortise
