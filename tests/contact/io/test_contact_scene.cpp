#include "analysis/io/scene_file.hpp"
#include "contact/io/contact_scene.hpp"
#include "core/error.hpp"

#include "support/text.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace mortise;

namespace {

// A block on a slab, the slab also given as a rigid NURBS surface from a sample file.
const std::string good = R"({
 "mortise_scene": 1,
 "bodies": [
  {"name": "block", "geometry": {"box": {"origin": [0, 0, 0], "size": [1, 1, 1]}},
   "refine": {"h": ["2"]}, "material": {"model": "neo_hookean", "E": 1.0, "nu": 0.3}},
  {"name": "slab", "geometry": {"box": {"origin": [-1, -1, -1], "size": [3, 3, 1]}},
   "discretization": {"type": "lagrange", "order": 2},
   "material": {"model": "neo_hookean", "E": 1.0, "nu": 0.3}}
 ],
 "contact": [
  {"name": "on-slab", "slave": {"body": "block", "face": "zmin"},
   "master": {"body": "slab", "face": "zmax"}, "method": "penalty", "eps_N": 100,
   "gauss_points": 4},
  {"slave": {"body": "block", "face": "zmin"},
   "master": {"plane": {"point": [0, 0, -0.5], "normal": [0, 0, 2]}}, "initial_gap": 0.01},
  {"slave": {"body": "block", "face": "xmin"},
   "master": {"geometry": "geometry/ironing_slab.json", "face": "zmax"}}
 ]
})";

std::string error_of(const std::string& text) {
  try {
    read_contact(parse_scene(text, "scene.json", MORTISE_SAMPLES_DIR));
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

using test::with;

} // namespace

TEST(ContactScene, ReadsAGoodScene) {
  const Scene scene = parse_scene(good, "scene.json", MORTISE_SAMPLES_DIR);
  const ContactScene contact = read_contact(scene);
  ASSERT_EQ(contact.pairs.size(), 3u);
  const ContactPair& a = contact.pairs[0];
  EXPECT_EQ(a.name, "on-slab");
  EXPECT_EQ(a.method, ContactMethod::penalty);
  EXPECT_EQ(a.eps_N, 100.0);
  EXPECT_DOUBLE_EQ(a.modulus, 0.5); // E* of two bodies of E = 1
  EXPECT_EQ(a.slave.n_gauss, 4);
  EXPECT_EQ(a.slave.n_points(), 9); // 2 x 2 trilinear elements on the face: 3 x 3 nodes
  EXPECT_EQ(a.master.body, 1);
  EXPECT_FALSE(a.master.facets.empty()); // a Lagrange master
  const ContactPair& b = contact.pairs[1];
  EXPECT_EQ(b.name, "block/zmin-plane");
  EXPECT_EQ(b.method, ContactMethod::augmented_lagrangian);
  // eps_N relative (MortarContact sets it): 10 E*/h, E* = 1 (a rigid master), h the diagonal of
  // the largest slave facet, sqrt(0.5) for 2 x 2 facets of 0.5.
  EXPECT_EQ(b.eps_N, 0.0);
  EXPECT_EQ(b.eps_N_relative, 10.0);
  EXPECT_DOUBLE_EQ(b.modulus, 1.0);
  EXPECT_NEAR(contact_stiffness(b), 1 / std::sqrt(0.5), 1e-12);
  EXPECT_EQ(b.slave.n_gauss, 6);
  EXPECT_EQ(b.active_set.initial_gap, 0.01);
  ASSERT_TRUE(b.master.plane.has_value());
  EXPECT_NEAR(b.master.plane->normal.z(), 1.0, 1e-15); // normalized
  const ContactPair& c = contact.pairs[2];
  EXPECT_TRUE(c.master.rigid());
  EXPECT_EQ(c.master.patches.size(), 1u);
  EXPECT_TRUE(c.master.patches[0].nodes.empty());
  EXPECT_EQ(b.active_set.growth_limit, 0.7);  // (the default)
  EXPECT_EQ(b.active_set.release_limit, 0.7); // (the default)
  // the optional keys of a pair are read
  const ContactPair tuned = read_contact(parse_scene(with(good, "\"initial_gap\": 0.01",
                                                          "\"initial_gap\": 0.01, "
                                                          "\"growth_limit\": 0.5, "
                                                          "\"release_limit\": 0.25, "
                                                          "\"hold_after\": 3, "
                                                          "\"open_support\": true, "
                                                          "\"kink_hysteresis\": 0.2"),
                                                     "scene.json", MORTISE_SAMPLES_DIR))
                                .pairs[1];
  EXPECT_EQ(tuned.active_set.growth_limit, 0.5);
  EXPECT_EQ(tuned.active_set.release_limit, 0.25);
  EXPECT_EQ(tuned.active_set.hold_after, 3);
  EXPECT_EQ(b.active_set.hold_after, 2); // (the default)
  EXPECT_TRUE(tuned.active_set.open_support);
  EXPECT_EQ(tuned.kink_hysteresis, 0.2);
  // a scene without contact has no pairs
  const std::string without = good.substr(0, good.find(",\n \"contact\"")) + "\n}";
  EXPECT_TRUE(read_contact(parse_scene(without, "scene.json", MORTISE_SAMPLES_DIR)).pairs.empty());
}

TEST(ContactScene, ErrorsNameTheFileAndTheJsonPath) {
  EXPECT_NE(error_of(with(good, "\"gauss_points\": 4", "\"gauss_points\": 4, \"mu\": 0.1"))
                .find("scene.json: contact[0]: unknown key \"mu\""),
            std::string::npos);
  EXPECT_NE(
      error_of(with(good, "\"body\": \"block\", \"face\": \"zmin\"},\n   \"master\": {\"body\"",
                    "\"body\": \"brick\", \"face\": \"zmin\"},\n   \"master\": {\"body\""))
          .find("scene.json: contact[0].slave.body: no body named \"brick\""),
      std::string::npos);
  EXPECT_NE(error_of(with(good, "\"face\": \"zmin\"},\n   \"master\": {\"body\"",
                          "\"face\": \"bottom\"},\n   \"master\": {\"body\""))
                .find("scene.json: contact[0].slave.face: no boundary named \"bottom\""),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"body\": \"slab\", \"face\": \"zmax\"",
                          "\"body\": \"slab\", \"face\": \"top\""))
                .find("scene.json: contact[0].master.face: no boundary named \"top\""),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"method\": \"penalty\"", "\"method\": \"lagrange\""))
                .find("contact[0].method: unknown method \"lagrange\"; expected al"),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"eps_N\": 100", "\"eps_N\": -1")).find("contact[0].eps_N: "),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"eps_N\": 100", "\"eps_N\": 100, \"eps_N_relative\": 2"))
                .find("contact[0].eps_N_relative: expected eps_N (absolute) or eps_N_relative"),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"gauss_points\": 4", "\"gauss_points\": 0"))
                .find("contact[0].gauss_points: expected 1 to 20 Gauss points"),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"normal\": [0, 0, 2]", "\"normal\": [0, 0, 0]"))
                .find("contact[1].master.plane.normal: expected a non-zero vector"),
            std::string::npos);
  EXPECT_NE(
      error_of(with(good, "\"initial_gap\": 0.01", "\"initial_gap\": 0.01, \"growth_limit\": 1"))
          .find("contact[1].growth_limit: expected a fraction >= 0 and < 1"),
      std::string::npos);
  EXPECT_NE(error_of(with(good, "\"initial_gap\": 0.01",
                          "\"initial_gap\": 0.01, \"release_limit\": -0.1"))
                .find("contact[1].release_limit: expected a fraction >= 0 and < 1"),
            std::string::npos);
  EXPECT_NE(
      error_of(with(good, "\"initial_gap\": 0.01", "\"initial_gap\": 0.01, \"hold_after\": -1"))
          .find("contact[1].hold_after: expected a number of switches >= 0"),
      std::string::npos);
  EXPECT_NE(error_of(with(good, "\"initial_gap\": 0.01", "\"initial_gap\": -0.01"))
                .find("contact[1].initial_gap: expected a gap >= 0"),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"master\": {\"body\": \"slab\", \"face\": \"zmax\"}",
                          "\"master\": {\"body\": \"block\", \"face\": \"zmax\"}"))
                .find("contact[0].master.body: self-contact is not supported"),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"master\": {\"body\": \"slab\", \"face\": \"zmax\"}",
                          "\"master\": {\"body\": \"slab\", \"plane\": {}}"))
                .find("contact[0].master: expected exactly one of plane"),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"geometry/ironing_slab.json\"", "\"geometry/none.json\""))
                .find("contact[2].master.geometry: "),
            std::string::npos);
  EXPECT_NE(error_of(with(good, "\"slave\": {\"body\": \"block\", \"face\": \"xmin\"}",
                          "\"slave\": {\"body\": \"block\", \"face\": \"xmin\"}, \"name\": "
                          "\"on-slab\""))
                .find("contact[2].name: a second contact pair named \"on-slab\""),
            std::string::npos);
}
