#include "geometry/io/brep_surfaces.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <array>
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

/// Knots and multiplicities of one direction as read (value, multiplicity pairs).
struct KnotRecord {
  std::vector<double> values;
  std::vector<int> multiplicities;
};

KnotRecord knot_record(Tokens& in, int n_knots) {
  KnotRecord r;
  for (int k = 0; k < n_knots; ++k) {
    r.values.push_back(in.number("a knot value"));
    r.multiplicities.push_back(in.integer("a knot multiplicity"));
  }
  return r;
}

/// The periodic B-spline of degree p with the n rows of `poles` (homogeneous coordinates, one
/// curve per column) and the knots of `record` (one period, first and last multiplicity equal,
/// the multiplicities but the last summing to n) as a clamped B-spline on the same period:
/// the flat knots are repeated with the period T on both sides of [u_0, u_0 + T], the poles
/// wrapped around, then u_0 and u_0 + T are inserted up to multiplicity p (Boehm's insertion,
/// The NURBS Book A5.1 with r = 1, valid for any knot sequence) and the part outside the period
/// is dropped.
/// Returns the clamped knot vector and replaces `poles`.
std::vector<double> clamp_periodic(int p, const KnotRecord& record, Eigen::MatrixXd& poles,
                                   const std::string& source) {
  const int n = static_cast<int>(poles.rows());
  const std::size_t k = record.values.size() - 1;
  long sum = 0;
  bool positive = true;
  for (std::size_t i = 0; i <= k; ++i) {
    positive = positive && record.multiplicities[i] >= 1;
    sum += i < k ? record.multiplicities[i] : 0;
  }
  MORTISE_CHECK(k >= 1 && n >= 1 && positive && record.values[k] > record.values[0] && sum == n &&
                    record.multiplicities[0] == record.multiplicities[k] &&
                    record.multiplicities[0] <= p && p >= 1,
                source << ": BREP Surfaces section: a periodic direction with " << n
                       << " poles has inconsistent knot multiplicities");
  const double u0 = record.values[0], T = record.values[k] - u0;
  std::vector<double> period; // the n flat knots of one period, in [u0, u0 + T)
  for (std::size_t i = 0; i < k; ++i)
    period.insert(period.end(), record.multiplicities[i], record.values[i]);
  // t_i = s_{i-2p} with s periodic: n + 4p + 1 knots for n + 3p poles (p more on each side
  // than the period needs, for the insertions next to its ends)
  std::vector<double> t;
  for (int i = 0; i < n + 4 * p + 1; ++i) {
    const int j = i - 2 * p;
    const int wraps = j >= 0 ? j / n : -((-j + n - 1) / n);
    t.push_back(period[j - wraps * n] + wraps * T);
  }
  // OpenCASCADE's first pole belongs to the function that starts p + 1 - m_0 flat knots before
  // u_0 (so that C(u_0) = P_0 where u_0 has multiplicity p); t_i starts s_{i-2p}
  const int m0 = record.multiplicities[0];
  Eigen::MatrixXd Q(n + 3 * p, poles.cols());
  for (int i = 0; i < n + 3 * p; ++i)
    Q.row(i) = poles.row(((i - p - m0 + 1) % n + n) % n);
  auto insert = [&](double u) {
    int span = p; // t_span <= u < t_span+1
    while (span + 1 < static_cast<int>(t.size()) && t[span + 1] <= u)
      ++span;
    Eigen::MatrixXd R(Q.rows() + 1, Q.cols());
    for (int i = 0; i <= span - p; ++i)
      R.row(i) = Q.row(i);
    for (int i = span - p + 1; i <= span; ++i) {
      const double alpha = (u - t[i]) / (t[i + p] - t[i]);
      R.row(i) = alpha * Q.row(i) + (1 - alpha) * Q.row(i - 1);
    }
    for (int i = span + 1; i <= Q.rows(); ++i)
      R.row(i) = Q.row(i - 1);
    t.insert(t.begin() + span + 1, u);
    Q = std::move(R);
  };
  for (int r = m0; r < p; ++r) {
    insert(u0);
    insert(u0 + T);
  }
  // u0 and u0 + T now have multiplicity p at t_a.. and t_b..: C(u0) = Q_{a-1}, C(u0+T) = Q_{b-1}
  const int a = static_cast<int>(std::find(t.begin(), t.end(), u0) - t.begin());
  const int b = static_cast<int>(std::find(t.begin(), t.end(), u0 + T) - t.begin());
  std::vector<double> knots(p + 1, u0);
  knots.insert(knots.end(), t.begin() + a + p, t.begin() + b);
  knots.insert(knots.end(), p + 1, u0 + T);
  poles = Q.middleRows(a - 1, b - a + 1);
  return knots;
}

std::vector<double> flat_knots(const KnotRecord& record) {
  std::vector<double> knots;
  for (std::size_t k = 0; k < record.values.size(); ++k)
    knots.insert(knots.end(), std::max(record.multiplicities[k], 0), record.values[k]);
  return knots;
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
    const std::array<bool, 2> periodic{in.integer("u periodic flag") != 0,
                                       in.integer("v periodic flag") != 0};
    const int du = in.integer("u degree");
    const int dv = in.integer("v degree");
    const int nu = in.integer("u pole count");
    const int nv = in.integer("v pole count");
    const int nku = in.integer("u knot count");
    const int nkv = in.integer("v knot count");
    ControlNet points; // the knots follow the poles
    Eigen::VectorXd weights;
    read_poles(in, rational, nu, nv, points, weights);
    const KnotRecord ru = knot_record(in, nku), rv = knot_record(in, nkv);
    if (!periodic[0] && !periodic[1]) {
      surface = NurbsPatch({KnotVector(du, flat_knots(ru)), KnotVector(dv, flat_knots(rv))},
                           std::move(points), std::move(weights));
      return true;
    }
    // A closed surface stored periodically (as CAD systems write cylinders): clamp each periodic
    // direction on its period, in homogeneous coordinates; grid(i, 4 j + c) for pole (i, j).
    Eigen::MatrixXd grid(nu, 4 * nv);
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const int a = i + nu * j;
        grid.block<1, 3>(i, 4 * j) = weights[a] * points.row(a);
        grid(i, 4 * j + 3) = weights[a];
      }
    std::vector<double> ku =
        periodic[0] ? clamp_periodic(du, ru, grid, in.source()) : flat_knots(ru);
    std::vector<double> kv = flat_knots(rv);
    const int mu = static_cast<int>(grid.rows());
    if (periodic[1]) { // the same on the transpose: rows over v
      Eigen::MatrixXd by_v(nv, 4 * mu);
      for (int i = 0; i < mu; ++i)
        for (int j = 0; j < nv; ++j)
          by_v.block<1, 4>(j, 4 * i) = grid.block<1, 4>(i, 4 * j);
      kv = clamp_periodic(dv, rv, by_v, in.source());
      const int rows_v = static_cast<int>(by_v.rows());
      grid.resize(mu, 4 * rows_v);
      for (int i = 0; i < mu; ++i)
        for (int j = 0; j < rows_v; ++j)
          grid.block<1, 4>(i, 4 * j) = by_v.block<1, 4>(j, 4 * i);
    }
    const int mv = static_cast<int>(grid.cols() / 4);
    points.resize(mu * mv, 3);
    weights.resize(mu * mv);
    for (int i = 0; i < mu; ++i)
      for (int j = 0; j < mv; ++j) {
        const int a = i + mu * j;
        weights[a] = grid(i, 4 * j + 3);
        points.row(a) = grid.block<1, 3>(i, 4 * j) / weights[a];
      }
    surface = NurbsPatch({KnotVector(du, std::move(ku)), KnotVector(dv, std::move(kv))},
                         std::move(points), std::move(weights));
    kind = "periodic B-spline surface";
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
