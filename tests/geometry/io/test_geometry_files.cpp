#include "core/error.hpp"
#include "geometry/constructors.hpp"
#include "geometry/io/file_utilities.hpp"
#include "geometry/io/geometry_file.hpp"
#include "geometry/io/gismo_xml.hpp"
#include "geometry/io/json_geometry.hpp"
#include "geometry/lagrange_mesh.hpp"
#include "geometry/quadrature.hpp"
#include "geometry/refinement.hpp"
#include "support/random_patches.hpp"
#include "support/tolerances.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include <filesystem>
#include <numbers>

#include <unistd.h>

using namespace mortise;

namespace {

MultiPatch random_model(std::mt19937& rng) {
  MultiPatch model = cylindrical_shell_sector({0.1, 0.2, 0.3}, 0.5, {0.1, 0.05}, 2.0, 0.7);
  model.patches[0] = elevate_degree(refine_uniformly(model.patches[0], 0, 3), 1, 1);
  model.patches[1] = elevate_degree(refine_uniformly(model.patches[1], 0, 3), 1, 1);
  model.patches.push_back(test::random_patch(rng, 3));
  model.patch_names.push_back("random");
  model.boundaries["odd & <named>"] = {{2, Side::w_max}};
  return model;
}

void expect_same_model(const MultiPatch& a, const MultiPatch& b) {
  ASSERT_EQ(a.patches.size(), b.patches.size());
  for (std::size_t p = 0; p < a.patches.size(); ++p)
    EXPECT_TRUE(a.patches[p] == b.patches[p]) << "patch " << p << " differs";
  EXPECT_EQ(a.boundaries, b.boundaries);
  ASSERT_EQ(a.interfaces.size(), b.interfaces.size());
  for (std::size_t i = 0; i < a.interfaces.size(); ++i) {
    EXPECT_EQ(a.interfaces[i].first, b.interfaces[i].first);
    EXPECT_EQ(a.interfaces[i].second, b.interfaces[i].second);
    EXPECT_EQ(a.interfaces[i].direction_map, b.interfaces[i].direction_map);
    EXPECT_EQ(a.interfaces[i].orientation, b.interfaces[i].orientation);
  }
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

} // namespace

TEST(JsonGeometry, RoundTripIsExact) {
  std::mt19937 rng(40);
  const MultiPatch model = random_model(rng);
  const MultiPatch back = parse_geometry_json(geometry_to_json(model), "model.json");
  expect_same_model(model, back); // bitwise equal doubles
  EXPECT_EQ(back.patch_names, model.patch_names);
  EXPECT_EQ(geometry_to_json(back), geometry_to_json(model));
}

TEST(JsonGeometry, DetectsInterfacesOnRequest) {
  MultiPatch model = cylindrical_shell_sector({0, 0, 0}, 0.5, {0.1, 0.1, 0.1}, 1.0, 1.0);
  const std::size_t declared = model.interfaces.size();
  model.interfaces.clear();
  std::string text = geometry_to_json(model);
  text.insert(text.rfind('}'), ",\"interfaces\": \"detect\"");
  const MultiPatch back = parse_geometry_json(text, "detect.json");
  EXPECT_EQ(back.interfaces.size(), declared);
}

TEST(JsonGeometry, ErrorsNameTheFileAndEntry) {
  const std::string good = geometry_to_json(box({0, 0, 0}, {1, 1, 1}));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  auto parse = [](const std::string& text) {
    return error_of([&] { parse_geometry_json(text, "bad.json"); });
  };
  EXPECT_NE(parse("{ \"patches\": [ ").find("bad.json: malformed JSON at line 1"),
            std::string::npos);
  EXPECT_NE(
      parse(with("\"degrees\"", "\"degree\"")).find("bad.json: patches[0]: unknown key \"degree\""),
      std::string::npos);
  const std::string decreasing = parse(with("[[0.0,0.0,1.0,1.0]", "[[0.0,0.0,-1.0,1.0]"));
  EXPECT_NE(decreasing.find("bad.json: patches[0].knots[0]"), std::string::npos) << decreasing;
  MultiPatch rational = box({0, 0, 0}, {1, 1, 1});
  std::string weighted = geometry_to_json(rational);
  weighted.insert(weighted.find("\"degrees\""), "\"weights\": [1,1,1,1,1,-2,1,1],");
  EXPECT_NE(parse(weighted).find("bad.json: patches[0].weights[5]: weight -2"), std::string::npos)
      << parse(weighted);
  EXPECT_NE(parse(with("\"w_max\"", "\"top\"")).find("unknown side \"top\""), std::string::npos);
  // knots that do not fit the degree and the control points
  const std::string misfit = parse(with("\"degrees\": [1,", "\"degrees\": [2,"));
  EXPECT_NE(misfit.find("bad.json: patches[0].knots[0]"), std::string::npos) << misfit;
  EXPECT_NE(error_of([] {
              read_geometry_json("/nonexistent/file.json");
            }).find("/nonexistent/file.json: no such file"),
            std::string::npos);
}

TEST(GismoXml, RoundTripIsExact) {
  std::mt19937 rng(41);
  MultiPatch model = random_model(rng);
  model.patch_names.clear(); // G+Smo files carry no patch names
  const std::string xml = gismo_xml(model);
  const MultiPatch back = parse_gismo_xml(xml, "model.xml");
  expect_same_model(model, back);
  EXPECT_EQ(gismo_xml(back), xml);
}

TEST(GismoXml, RoundTripOfCurvesAndSurfaces) {
  std::mt19937 rng(42);
  for (int dim = 1; dim <= 2; ++dim)
    for (const bool rational : {false, true}) {
      MultiPatch model;
      model.patches = {test::random_patch(rng, dim, rational),
                       test::random_patch(rng, dim, rational)};
      const std::string xml = gismo_xml(model);
      EXPECT_NE(xml.find(dim == 1 ? (rational ? "\"Nurbs\"" : "\"BSpline\"")
                                  : (rational ? "\"TensorNurbs2\"" : "\"TensorBSpline2\"")),
                std::string::npos)
          << xml;
      expect_same_model(model, parse_gismo_xml(xml, "model.xml"));
    }
}

TEST(GismoXml, ReadsTheGismoSampleFiles) {
  const std::string dir = MORTISE_GISMO_DATA_DIR;
  const MultiPatch fichera = read_gismo_xml(dir + "/fichera.xml");
  ASSERT_EQ(fichera.patches.size(), 7u);
  EXPECT_EQ(fichera.interfaces.size(), 9u);
  EXPECT_TRUE(fichera.boundaries.empty()); // its <boundary> lists exactly the free sides
  EXPECT_EQ(free_sides(fichera).size(), 24u);
  double volume = 0.0;
  for (const NurbsPatch& p : fichera.patches)
    volume += measure(p, 2);
  EXPECT_NEAR(volume, 7.0, test::quadrature_measure); // the cube [-1, 1]^3 less one octant
  // Detection finds the same interfaces as the file declares.
  MultiPatch undeclared = fichera;
  undeclared.interfaces.clear();
  EXPECT_EQ(detect_interfaces(undeclared, 1e-12).size(), 9u);
  // Patch 6's first control point is (-1, 0, 0) per the file, and the trilinear map there.
  EXPECT_LT((evaluate(fichera.patches[1], {1, 1, 1}) - Eigen::Vector3d(1, 1, 1)).norm(),
            test::tight_round_off);

  const MultiPatch g = read_gismo_xml(dir + "/GshapedVolume.xml");
  ASSERT_EQ(g.patches.size(), 1u);
  EXPECT_EQ(g.patches[0].degree(0), 2);
  EXPECT_EQ(g.patches[0].n_basis(0), 9);
  // The corner (0, 0, 0) of the parameter box is the first control point (0.737 0.631 0).
  EXPECT_LT((evaluate(g.patches[0], {0, 0, 0}) - Eigen::Vector3d(0.737, 0.631, 0.0)).norm(),
            test::tight_round_off);

  const MultiPatch cube = read_gismo_xml(dir + "/cube.xml");
  EXPECT_GE(cube.patches.size(), 1u);
  EXPECT_NEAR(measure(cube.patches[0], 2), 1.0, test::quadrature_measure);
}

TEST(GismoXml, ErrorsNameTheFileAndElement) {
  const std::string good = gismo_xml(box({0, 0, 0}, {1, 1, 1}));
  auto parse = [](const std::string& text) {
    return error_of([&] { parse_gismo_xml(text, "bad.xml"); });
  };
  EXPECT_NE(parse("<xml><Geometry").find("bad.xml: malformed XML at line 1"), std::string::npos);
  std::string t = good;
  t.replace(t.find("TensorBSpline3"), 14, "TensorTSpline3");
  EXPECT_NE(parse(t).find("unsupported geometry type \"TensorTSpline3\""), std::string::npos);
  t = good;
  t.replace(t.find("0 0 1 1"), 7, "0 1 0 1");
  const std::string decreasing = parse(t);
  EXPECT_NE(decreasing.find("bad.xml: <KnotVector> at line"), std::string::npos) << decreasing;
  EXPECT_NE(decreasing.find("must not decrease"), std::string::npos) << decreasing;
  t = good;
  t.replace(t.find("   1 1 1\n"), 9, "");
  EXPECT_NE(parse(t).find("calls for 8 control points"), std::string::npos) << parse(t);
  // an integer beyond int in an interface list (fuzz_gismo_xml's finding: the cast was
  // undefined behaviour, UBSan stopped it) is an input error
  std::ifstream in(std::string(MORTISE_GISMO_DATA_DIR) + "/fuzz_gismo_int_overflow.xml");
  const std::string overflow((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  ASSERT_FALSE(overflow.empty());
  EXPECT_NE(parse(overflow).find("expected an integer, got 32222222222222221312"),
            std::string::npos)
      << parse(overflow);
}

TEST(GismoXml, ClosedRingWithRepeatedKnots) {
  // A full circle ring: knots 0 0 0 .25 .25 .5 .5 .75 .75 1 1 1; the patch meets itself.
  const MultiPatch ring =
      cylindrical_shell_sector({0, 0, 0}, 1.0, {0.25}, 2 * std::numbers::pi, 1.0);
  MultiPatch closed = ring;
  closed.interfaces = detect_interfaces(ring, 1e-12);
  ASSERT_EQ(closed.interfaces.size(), 1u);
  const MultiPatch back = parse_gismo_xml(gismo_xml(closed), "ring.xml");
  expect_same_model(closed, back);
  EXPECT_EQ(back.patches[0].knot_vector(0).multiplicity(0.5), 2);
  EXPECT_NEAR(measure(back.patches[0], 16), std::numbers::pi * (1.5625 - 1.0),
              test::quadrature_measure);
}

TEST(GismoXml, FicheraCornerConvertsWithSharedNodes) {
  // The G+Smo Fichera corner: 7 unit cubes with 9 declared interfaces (some of them with reversed
  // normal orientation). Converted to Lagrange elements, the nodes on the interfaces are shared.
  MultiPatch fichera = read_gismo_xml(std::string(MORTISE_GISMO_DATA_DIR) + "/fichera.xml");
  for (NurbsPatch& cube : fichera.patches)
    for (int d = 0; d < 3; ++d)
      cube = refine_uniformly(cube, d, 2);
  check_multipatch(fichera, 1e-12);
  for (int p = 1; p <= 3; ++p) {
    const LagrangeMesh mesh = to_lagrange(fichera, {p, NodePlacement::equispaced, false, ""});
    const int n = 2 * p; // node intervals per unit cube edge
    // the node grid of [-1, 1]^3 less the nodes inside the missing octant
    EXPECT_EQ(mesh.n_nodes(), (2 * n + 1) * (2 * n + 1) * (2 * n + 1) - n * n * n) << "p = " << p;
    EXPECT_EQ(mesh.n_elements(), 7 * 8);
  }
}

TEST(GeometryFile, ReadingTiesTheSeamOfAClosedPatchAndReversesALeftHandedOne) {
  // A full ring (u closes on itself at u = 0 = 1) written with its w direction reversed, so
  // det dX/dxi < 0 everywhere, and with no interface: read back it is the right-handed ring
  // with its seam tied, and both repairs are said.
  const MultiPatch ring =
      cylindrical_shell_sector({0, 0, 0}, 1.0, {0.25}, 2 * std::numbers::pi, 1.0);
  ASSERT_TRUE(ring.interfaces.empty());
  ASSERT_EQ(orientation(ring.patches[0]), 1);
  MultiPatch left = ring;
  left.patches[0] = reverse_direction(ring.patches[0], 2);
  for (auto& [name, sides] : left.boundaries)
    for (PatchSide& s : sides)
      s.side = s.side == Side::w_min ? Side::w_max : (s.side == Side::w_max ? Side::w_min : s.side);
  EXPECT_EQ(orientation(left.patches[0]), -1);
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("mortise_left_ring_" + std::to_string(getpid()) + ".json");
  write_geometry(left, file.string());
  std::vector<std::string> notes;
  const MultiPatch back = read_geometry(file.string(), &notes);
  std::filesystem::remove(file);
  EXPECT_TRUE(back.patches[0] == ring.patches[0]);
  EXPECT_EQ(back.boundaries, ring.boundaries); // front is w_min again, at y min
  ASSERT_EQ(back.interfaces.size(), 1u);
  const Interface& seam = back.interfaces[0];
  EXPECT_EQ(seam.first, (PatchSide{0, Side::u_min}));
  EXPECT_EQ(seam.second, (PatchSide{0, Side::u_max}));
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[0].find("patch 0 is left-handed"), std::string::npos) << notes[0];
  EXPECT_NE(notes[1].find("coincide: tied"), std::string::npos) << notes[1];
  int n_global = 0;
  global_control_points(back, n_global);
  EXPECT_EQ(n_global, ring.patches[0].n_control_points() - 2 * 2); // the seam: 2 x 2 shared
}

TEST(GeometryFile, ReversingALeftHandedPatchKeepsItsInterfacesConforming) {
  // Two boxes side by side tied at x = 1; the second one's w reversed: the repair flips the
  // interface's orientation along w, and the interface still conforms.
  MultiPatch model = box({0, 0, 0}, {1, 1, 1});
  const MultiPatch second = box({1, 0, 0}, {1, 1, 1});
  model.patches.push_back(reverse_direction(second.patches[0], 2));
  model.boundaries["top"] = {{0, Side::w_max}, {1, Side::w_min}};
  model.interfaces = detect_interfaces(model, 1e-12);
  ASSERT_EQ(model.interfaces.size(), 1u);
  const std::vector<int> reversed = reorient_left_handed(model);
  ASSERT_EQ(reversed, std::vector<int>{1});
  EXPECT_EQ(orientation(model.patches[1]), 1);
  EXPECT_TRUE(is_conforming(model, model.interfaces[0], 1e-12));
  EXPECT_EQ(model.boundaries["top"][1], (PatchSide{1, Side::w_max}));
}

TEST(FileUtilities, AnIncompleteFileIsNeverRenamedIntoPlace) {
  // A temporary cut short (as on a full disk, where a writer may still report success): the
  // check throws naming the final path, removes the temporary, and the previous file stays.
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / ("mortise_final_" + std::to_string(getpid()) + ".vtu")).string();
  const std::string temporary = temporary_beside(path, ".vtu");
  write_text_file_atomically(path, "previous\n");
  write_text_file_atomically(temporary, "<VTKFile>\n  <AppendedData>\n_abc");
  try {
    check_written(temporary, path, std::nullopt, "</VTKFile>\n");
    ADD_FAILURE() << "a truncated file passed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": writing failed"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(temporary));
  EXPECT_EQ(read_text_file(path), "previous\n");
  // the size check: 9 bytes written where 10 were meant
  write_text_file_atomically(temporary, "123456789");
  EXPECT_THROW(check_written(temporary, path, 10, ""), Error);
  write_text_file_atomically(temporary, "x</VTKFile>\n");
  EXPECT_NO_THROW(check_written(temporary, path, 12, "</VTKFile>\n"));
  std::filesystem::remove(temporary);
  std::filesystem::remove(path);
}
