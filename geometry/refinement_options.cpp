#include "geometry/refinement_options.hpp"

#include "core/error.hpp"

#include <charconv>
#include <sstream>

namespace mortise {
namespace {

std::vector<std::string> split_string(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator))
    parts.push_back(part);
  return parts;
}

double parse_number(const std::string& text, const std::string& option, const std::string& value) {
  double result = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), result);
  MORTISE_CHECK(error == std::errc() && end == text.data() + text.size() && !text.empty(),
                "--" << option << " " << value << ": \"" << text << "\" is not a number");
  return result;
}

int parse_integer(const std::string& text, const std::string& option, const std::string& value) {
  int result = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), result);
  MORTISE_CHECK(error == std::errc() && end == text.data() + text.size() && !text.empty(),
                "--" << option << " " << value << ": \"" << text << "\" is not an integer");
  return result;
}

/// "u=VALUE" -> ({0}, "VALUE"); "VALUE" -> ({0, 1, 2}, "VALUE").
std::pair<std::vector<int>, std::string> directions_and_value(const std::string& spec,
                                                              const std::string& option) {
  const std::size_t equals = spec.find('=');
  if (equals == std::string::npos)
    return {{0, 1, 2}, spec};
  const std::string name = spec.substr(0, equals);
  const std::string value = spec.substr(equals + 1);
  if (name == "u")
    return {{0}, value};
  if (name == "v")
    return {{1}, value};
  if (name == "w")
    return {{2}, value};
  if (name == "all")
    return {{0, 1, 2}, value};
  throw Error("--" + option + " " + spec + ": unknown direction \"" + name +
              "\"; expected u, v, w or all");
}

} // namespace

RefinementOptions parse_refinement_options(const std::vector<std::string>& elevate,
                                           const std::vector<std::string>& split,
                                           const std::vector<std::string>& insert,
                                           const std::vector<std::string>& grade,
                                           const std::string& order) {
  RefinementOptions options;
  for (const std::string& spec : elevate) {
    const auto [directions, value] = directions_and_value(spec, "elevate");
    const int t = parse_integer(value, "elevate", spec);
    MORTISE_CHECK(t >= 0, "--elevate " << spec << ": the elevation must be >= 0");
    for (const int d : directions)
      options.directions[d].elevate += t;
  }
  for (const std::string& spec : split) {
    const auto [directions, value] = directions_and_value(spec, "h");
    const int k = parse_integer(value, "h", spec);
    MORTISE_CHECK(k >= 1, "--h " << spec << ": every span splits into at least 1 part");
    for (const int d : directions)
      options.directions[d].split *= k;
  }
  for (const std::string& spec : insert) {
    const auto [directions, value] = directions_and_value(spec, "insert");
    MORTISE_CHECK(directions.size() == 1,
                  "--insert " << spec << ": name one direction, e.g. u=0.25,0.5");
    for (const std::string& knot : split_string(value, ','))
      options.directions[directions[0]].knots.push_back(parse_number(knot, "insert", spec));
  }
  for (const std::string& spec : grade) {
    const auto [directions, value] = directions_and_value(spec, "grade");
    MORTISE_CHECK(directions.size() == 1,
                  "--grade " << spec << ": name one direction, e.g. u=max:20:0.75:0.1");
    const std::vector<std::string> parts = split_string(value, ':');
    MORTISE_CHECK(parts.size() == 4,
                  "--grade " << spec << ": expected SIDE:N:F:L or SIDE:N:geometric:R");
    Grading grading;
    MORTISE_CHECK(parts[0] == "min" || parts[0] == "max",
                  "--grade " << spec << ": side \"" << parts[0] << "\" is not min or max");
    grading.toward_max = parts[0] == "max";
    grading.n_elements = parse_integer(parts[1], "grade", spec);
    if (parts[2] == "geometric") {
      grading.law = Grading::Law::geometric;
      grading.ratio = parse_number(parts[3], "grade", spec);
    } else {
      grading.fraction_elements = parse_number(parts[2], "grade", spec);
      grading.fraction_length = parse_number(parts[3], "grade", spec);
    }
    // the law and the size checked here, where the elements are counted, with the option named
    MORTISE_CHECK(grading.n_elements <= refinement_limit(),
                  "--grade " << spec << ": " << grading.n_elements << " elements, more than the "
                             << refinement_limit()
                             << " control points mortise refines to (--max-control-points "
                                "raises it)");
    try {
      check_grading(grading);
    } catch (const Error& error) {
      throw Error("--grade " + spec + ": " + error.what());
    }
    options.directions[directions[0]].grading = grading;
  }
  if (order == "elevate-first")
    options.order = RefinementOrder::elevate_then_insert;
  else if (order == "insert-first")
    options.order = RefinementOrder::insert_then_elevate;
  else
    throw Error("--order " + order + ": expected elevate-first (k-refinement) or insert-first");
  return options;
}

MultiPatch apply_refinement(const MultiPatch& multipatch, const RefinementOptions& options) {
  MultiPatch refined = multipatch;
  const int dim = multipatch.parametric_dimension();
  for (int d = dim; d < 3; ++d) {
    const DirectionRefinement& r = options.directions[d];
    MORTISE_CHECK(r.elevate == 0 && r.split == 1 && r.knots.empty() && !r.grading,
                  "direction "
                      << "uvw"[d] << " does not exist in a model with " << dim
                      << " parametric directions");
  }
  // The size it will have, bounded from below (one new control point per new span, none per
  // elevation of an interior knot): a refinement past the bound is refused before it allocates.
  double at_least = 0.0, elements = 0.0;
  for (const NurbsPatch& patch : multipatch.patches) {
    double points = 1.0, spans_of_patch = 1.0;
    for (int d = 0; d < dim; ++d) {
      const DirectionRefinement& r = options.directions[d];
      const KnotVector& knots = patch.knot_vector(d);
      const double spans =
          r.grading ? r.grading->n_elements : static_cast<double>(knots.unique_knots().size() - 1);
      points *=
          (spans + static_cast<double>(r.knots.size())) * r.split + knots.degree() + r.elevate;
      spans_of_patch *= (spans + static_cast<double>(r.knots.size())) * r.split;
    }
    at_least += points;
    elements += spans_of_patch;
  }
  const double limit = refinement_limit();
  MORTISE_CHECK(at_least <= limit,
                "the refinement would make at least "
                    << at_least << " control points, more than the " << limit
                    << " mortise refines to (and " << elements << " elements; "
                    << at_least * 32 / (1 << 30)
                    << " GiB of coordinates and weights alone; --max-control-points raises it)");
  for (NurbsPatch& patch : refined.patches)
    for (int d = 0; d < dim; ++d) {
      const DirectionRefinement& r = options.directions[d];
      const bool elevate_first = options.order == RefinementOrder::elevate_then_insert;
      if (elevate_first)
        patch = elevate_degree(patch, d, r.elevate);
      if (r.grading)
        patch = grade(patch, d, *r.grading);
      patch = insert_knots(patch, d, r.knots);
      patch = refine_uniformly(patch, d, r.split);
      if (!elevate_first)
        patch = elevate_degree(patch, d, r.elevate);
    }
  for (const Interface& f : refined.interfaces)
    MORTISE_CHECK(is_conforming(refined, f, 1e-10 * model_size(refined)),
                  "the refinement breaks the conforming interface between patch "
                      << f.first.patch << " " << side_name(f.first.side) << " and patch "
                      << f.second.patch << " " << side_name(f.second.side)
                      << ": the patches' directions there do not line up the same way, so "
                         "refine the matching directions alike");
  return refined;
}

double& refinement_limit() {
  static double limit = 1e8;
  return limit;
}

} // namespace mortise
