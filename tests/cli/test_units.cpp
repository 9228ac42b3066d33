// The same scene in other consistent units gives the same Newton history and the same answer:
// the residual's norm adds forces to forces (the multiplier equations weighted by the larger of
// eps_N and the contact stiffness E*/h, MortarContact::residual_weights()), every tolerance is
// relative, and the default eps_N is in units of that stiffness.
#include "support/scene_runs.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

using Json = nlohmann::json;

namespace {

class Units : public mortise::test::InTemporaryDirectory {
protected:
  Units() : InTemporaryDirectory("mortise_units") {}

  /// The Hertz sample, on its own grading or on the coarse one (u 16, w 6).
  static Json hertz(bool coarse) {
    Json scene =
        mortise::test::sample_scene("hertz/hertz.json", {{"vtu", false}, {"report", false}});
    if (coarse)
      scene["bodies"][0]["refine"]["grade"] = {"u=max:16:0.75:0.053", "w=max:6:0.75:0.1"};
    return scene;
  }

  /// `scene` with every stress (E, pressures, eps_N per length) times `stress` and every length
  /// times `length`: its geometry file's control points too.
  Json scaled(Json scene, double stress, double length) {
    for (Json& body : scene["bodies"]) {
      std::ifstream in(body["geometry"].get<std::string>());
      Json geometry = Json::parse(in);
      for (Json& patch : geometry["patches"])
        for (Json& point : patch["control_points"])
          for (Json& x : point)
            x = x.get<double>() * length;
      const std::filesystem::path file =
          dir / ("scaled_" + body["name"].get<std::string>() + ".json");
      std::ofstream(file) << geometry.dump();
      body["geometry"] = file.string();
      body["material"]["E"] = body["material"]["E"].get<double>() * stress;
    }
    for (Json& load : scene["loads"]) {
      if (load.contains("pressure"))
        load["pressure"] = load["pressure"].get<double>() * stress;
      if (load.contains("projected"))
        load["projected"]["magnitude"] = load["projected"]["magnitude"].get<double>() * stress;
    }
    for (Json& pair : scene["contact"]) {
      pair["eps_N"] = pair["eps_N"].get<double>() * stress / length;
      pair["initial_gap"] = pair["initial_gap"].get<double>() * length;
      for (Json& x : pair["master"]["plane"]["point"])
        x = x.get<double>() * length;
      for (Json& x : pair["profile"]["center"])
        x = x.get<double>() * length;
      pair["profile"]["hertz"]["a"] = pair["profile"]["hertz"]["a"].get<double>() * length;
      pair["profile"]["hertz"]["p0"] = pair["profile"]["hertz"]["p0"].get<double>() * stress;
    }
    return scene;
  }

  Json summary_of(const Json& scene, const std::string& name) {
    const auto [status, output] = mortise::test::run_scene_in(dir, scene, name);
    EXPECT_EQ(status, 0) << output;
    std::ifstream in(dir / name / "summary.json");
    return Json::parse(in);
  }
};

/// |a - b| <= tolerance |b|.
::testing::AssertionResult agree(double a, double b, double tolerance) {
  if (std::abs(a - b) <= tolerance * std::abs(b))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " against " << b << " (relative difference "
                                       << std::abs(a - b) / std::abs(b) << ")";
}

/// The Newton history (iterations, cutbacks, |r_k| / |r_0| while it is above 1e-6, where the
/// round-off of either run is below 1e-10 of it) and the Hertz errors (relative: p_max / p0 - 1,
/// ...) of two runs, to 1e-8; the contact force in units of stress x length^2.
void expect_same_run(const Json& run, const Json& reference, double force_unit) {
  ASSERT_EQ(run["steps"].size(), reference["steps"].size());
  for (std::size_t s = 0; s < run["steps"].size(); ++s) {
    const Json &a = run["steps"][s], &b = reference["steps"][s];
    EXPECT_EQ(a["iterations"], b["iterations"]) << "step " << s + 1;
    EXPECT_EQ(a["cutbacks"], b["cutbacks"]) << "step " << s + 1;
    ASSERT_EQ(a["residuals"].size(), b["residuals"].size());
    const double r0 = a["residuals"][0], q0 = b["residuals"][0];
    for (std::size_t k = 1; k < a["residuals"].size(); ++k)
      if (b["residuals"][k].get<double>() > 1e-6 * q0) {
        EXPECT_TRUE(
            agree(a["residuals"][k].get<double>() / r0, b["residuals"][k].get<double>() / q0, 1e-8))
            << "step " << s + 1 << ", iteration " << k;
      }
  }
  const Json &c = run["contact"][0], &d = reference["contact"][0];
  EXPECT_EQ(c["steps"].back()["active"], d["steps"].back()["active"]);
  EXPECT_TRUE(agree(c["steps"].back()["force"][2].get<double>() / force_unit,
                    d["steps"].back()["force"][2].get<double>(), 1e-8));
  for (const char* error : {"peak_error", "radius_error", "l2_error"}) // (relative errors)
    EXPECT_NEAR(c["profile"]["hertz"][error], d["profile"]["hertz"][error], 1e-8) << error;
}

} // namespace

TEST_F(Units, HertzInGigapascalsAndMillimetresHasTheSameNewtonHistoryAndErrors) {
  // Stresses x 1e12, lengths x 1e-3: forces x 1e6, eps_N (a stress per length) x 1e15.
  for (const bool coarse : {false, true}) {
    const std::string name = coarse ? "coarse" : "sample";
    const Json reference = summary_of(hertz(coarse), name);
    const Json run = summary_of(scaled(hertz(coarse), 1e12, 1e-3), name + "_scaled");
    SCOPED_TRACE(name);
    expect_same_run(run, reference, 1e12 * 1e-6);
  }
}

TEST_F(Units, AStiffMaterialWithASmallEpsNConvergesToTheSameAnswer) {
  // E and the loads x 1e12 with eps_N left at 10: the augmented Lagrangian's answer does not
  // depend on eps_N, and the gaps of the points that turn active are weighed as forces (by the
  // contact stiffness E*/h, far above eps_N here), so no step is "converged" while they are
  // open.
  Json stiff = scaled(hertz(true), 1e12, 1);
  stiff["contact"][0]["eps_N"] = 10;
  const Json reference = summary_of(hertz(true), "coarse");
  const Json run = summary_of(stiff, "stiff");
  EXPECT_GE(run["steps"][0]["iterations"].get<int>(), 2);
  for (const char* error : {"peak_error", "radius_error", "l2_error"})
    EXPECT_NEAR(run["contact"][0]["profile"]["hertz"][error],
                reference["contact"][0]["profile"]["hertz"][error], 1e-6)
        << error;
}
