#include "geometry/io/brep_surfaces.hpp"

#include "geometry/error.hpp"

#include <sstream>

namespace mortise {
namespace {

class Tokens {
public:
  Tokens(const std::string& text, std::size_t start, std::string source)
      : in_(text.substr(start)), source_(std::move(source)) {}
  double number(const char* what) {
    double value = 0.0;
    MORTISE_CHECK(in_ >> value, source_ << ": BREP Surfaces section: expected " << what);
    return value;
  }
  int integer(const char* what) { return static_cast<int>(number(what)); }
  void skip(int n, const char* what) {
    for (int i = 0; i < n; ++i)
      number(what);
  }
  const std::string& source() const { return source_; }

private:
  std::istringstream in_;
  std::string source_;
};

KnotVector knots_from(Tokens& in, int degree, int n_knots) {
  std::vector<double> knots;
  for (int k = 0; k < n_knots; ++k) {
    const double value = in.number("a knot value");
    const int multiplicity = in.integer("a knot multiplicity");
    knots.insert(knots.end(), multiplicity, value);
  }
  return KnotVector(degree, std::move(knots));
}

/// Poles stored u outer, v inner (v fastest) -> mortise's order (u fastest).
void read_poles(Tokens& in, bool rational, int nu, int nv, ControlNet& points,
                Eigen::VectorXd& weights) {
  points.resize(nu * nv, 3);
  weights = Eigen::VectorXd::Ones(nu * nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = i + nu * j;
      for (int c = 0; c < 3; ++c)
        points(a, c) = in.number("a pole coordinate");
      if (rational)
        weights[a] = in.number("a pole weight");
    }
}

/// One 3D curve record (the basis of extrusion and revolution surfaces).
void skip_curve(Tokens& in) {
  const int type = in.integer("a curve type");
  switch (type) {
  case 1:
    in.skip(6, "line data");
    break;
  case 2:
    in.skip(13, "circle data");
    break;
  case 3:
    in.skip(14, "ellipse data");
    break;
  case 4:
    in.skip(13, "parabola data");
    break;
  case 5:
    in.skip(14, "hyperbola data");
    break;
  case 6: {
    const bool rational = in.integer("rational flag") != 0;
    const int degree = in.integer("degree");
    in.skip((degree + 1) * (rational ? 4 : 3), "Bezier curve poles");
    break;
  }
  case 7: {
    const bool rational = in.integer("rational flag") != 0;
    in.integer("periodic flag");
    in.integer("degree");
    const int n_poles = in.integer("pole count");
    const int n_knots = in.integer("knot count");
    in.skip(n_poles * (rational ? 4 : 3) + 2 * n_knots, "B-spline curve data");
    break;
  }
  case 8:
    in.skip(2, "trimming parameters");
    skip_curve(in);
    break;
  case 9:
    in.skip(4, "offset data");
    skip_curve(in);
    break;
  default:
    throw Error(in.source() + ": BREP Surfaces section: unknown curve type " +
                std::to_string(type));
  }
}

/// Reads one surface record; returns true and sets `surface` for B-spline and Bezier surfaces.
bool read_surface(Tokens& in, NurbsPatch& surface, std::string& kind) {
  const int type = in.integer("a surface type");
  switch (type) {
  case 1:
    kind = "plane";
    in.skip(12, "plane data");
    return false;
  case 2:
    kind = "cylinder";
    in.skip(13, "cylinder data");
    return false;
  case 3:
    kind = "cone";
    in.skip(14, "cone data");
    return false;
  case 4:
    kind = "sphere";
    in.skip(13, "sphere data");
    return false;
  case 5:
    kind = "torus";
    in.skip(14, "torus data");
    return false;
  case 6:
    kind = "linear extrusion";
    in.skip(3, "extrusion direction");
    skip_curve(in);
    return false;
  case 7:
    kind = "surface of revolution";
    in.skip(6, "revolution axis");
    skip_curve(in);
    return false;
  case 8: {
    kind = "Bezier surface";
    const bool rational = (in.integer("u rational flag") + in.integer("v rational flag")) != 0;
    const int du = in.integer("u degree");
    const int dv = in.integer("v degree");
    auto bezier_knots = [](int p) {
      std::vector<double> k(p + 1, 0.0);
      k.insert(k.end(), p + 1, 1.0);
      return KnotVector(p, k);
    };
    ControlNet points;
    Eigen::VectorXd weights;
    read_poles(in, rational, du + 1, dv + 1, points, weights);
    surface =
        NurbsPatch({bezier_knots(du), bezier_knots(dv)}, std::move(points), std::move(weights));
    return true;
  }
  case 9: {
    kind = "B-spline surface";
    const bool rational = (in.integer("u rational flag") + in.integer("v rational flag")) != 0;
    const bool periodic = (in.integer("u periodic flag") + in.integer("v periodic flag")) != 0;
    const int du = in.integer("u degree");
    const int dv = in.integer("v degree");
    const int nu = in.integer("u pole count");
    const int nv = in.integer("v pole count");
    const int nku = in.integer("u knot count");
    const int nkv = in.integer("v knot count");
    if (periodic) { // its knots are not an open knot vector: skip the record
      in.skip(nu * nv * (rational ? 4 : 3) + 2 * (nku + nkv), "periodic B-spline data");
      kind = "periodic B-spline surface";
      return false;
    }
    ControlNet points; // the knots follow the poles
    Eigen::VectorXd weights;
    read_poles(in, rational, nu, nv, points, weights);
    KnotVector ku = knots_from(in, du, nku);
    KnotVector kv = knots_from(in, dv, nkv);
    surface = NurbsPatch({std::move(ku), std::move(kv)}, std::move(points), std::move(weights));
    return true;
  }
  case 10: {
    in.skip(4, "trimming parameters");
    const bool found = read_surface(in, surface, kind);
    kind = "trimmed " + kind;
    return found;
  }
  case 11:
    kind = "offset surface";
    in.skip(1, "offset value");
    {
      NurbsPatch ignored;
      std::string basis;
      read_surface(in, ignored, basis);
    }
    return false;
  default:
    throw Error(in.source() + ": BREP Surfaces section: unknown surface type " +
                std::to_string(type));
  }
}

} // namespace

BrepSurfaces parse_brep_surfaces(const std::string& text, const std::string& source) {
  BrepSurfaces result;
  const std::size_t section = text.find("\nSurfaces ");
  if (section == std::string::npos)
    return result; // a file without surfaces
  Tokens in(text, section + 10, source);
  const int n = in.integer("the surface count");
  for (int s = 1; s <= n; ++s) {
    NurbsPatch surface;
    std::string kind;
    try {
      if (read_surface(in, surface, kind)) {
        result.surfaces.push_back(std::move(surface));
        result.record.push_back(s);
      } else {
        result.skipped.push_back("surface " + std::to_string(s) + " (" + kind + ")");
      }
    } catch (const Error& e) {
      throw Error(std::string(e.what()).find(source) == 0
                      ? std::string(e.what())
                      : source + ": BREP surface " + std::to_string(s) + ": " + e.what());
    }
  }
  return result;
}

} // namespace mortise
