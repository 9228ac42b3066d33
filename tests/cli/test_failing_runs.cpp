// Runs of scenes that must fail with a clear message, in-process (run_scene), in both builds:
// under the sanitizers too, which see what a crash would not show (a read of freed memory).
#include "support/scene_runs.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using Json = nlohmann::json;

namespace {

class FailingRuns : public mortise::test::InTemporaryDirectory {
protected:
  FailingRuns() : InTemporaryDirectory("mortise_failing_runs") {}

  static Json sample(const std::string& name) {
    return mortise::test::sample_scene(name, {{"vtu", false}, {"report", false}});
  }
  mortise::test::CommandResult run(const Json& scene, const std::string& name) {
    return mortise::test::run_scene_in(dir, scene, name);
  }
};

} // namespace

TEST_F(FailingRuns, HertzWithThePlaneFacingAwayEndsWithAClearFailure) {
  // The Hertz sample on a coarse grading with the plane's normal flipped: the first step fails
  // after its cutback and is relaxed, which rolls the contact back before any state was
  // committed (once a read of freed memory: a crash). The run ends with exit 1, a message
  // naming the step, and a summary.json that says why.
  Json scene = sample("hertz/hertz.json");
  scene["contact"][0]["master"]["plane"]["normal"] = {0, 0, -1};
  scene["bodies"][0]["refine"]["grade"] = {"u=max:16:0.75:0.1", "w=max:6:0.75:0.1"};
  scene["solver"] = {{"max_cutbacks", 1}, {"max_relaxation_iterations", 5}};
  const auto [status, output] = run(scene, "flipped");
  EXPECT_EQ(status, 1) << output;
  EXPECT_NE(output.find("step 1/1 did not converge"), std::string::npos) << output;
  EXPECT_NE(output.find("relaxed to t = 1"), std::string::npos) << output;
  std::ifstream in(dir / "flipped" / "summary.json");
  const Json summary = Json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["failure"]["step"], 1);
}

TEST_F(FailingRuns, LameWithoutAnyConditionOnXIsRefusedNamingTheFreeTranslation) {
  // The Lame sample without its yz symmetry plane and its axis condition, the only ones that
  // hold x: a linear scene whose stiffness has the x translation in its null space. Refused
  // before anything is solved, with the body and the motion named.
  Json scene = sample("lame/lame.json");
  Json kept = Json::array();
  for (const Json& c : scene["boundary_conditions"])
    if (c["face"] != "symmetry_yz" && c["face"] != "axis")
      kept.push_back(c);
  scene["boundary_conditions"] = kept;
  const auto [status, output] = run(scene, "free");
  EXPECT_EQ(status, 1) << output;
  EXPECT_NE(output.find("body \"sphere\" can move as a rigid body (translation along x)"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("nothing solved"), std::string::npos) << output;
  std::ifstream in(dir / "free" / "summary.json");
  EXPECT_EQ(Json::parse(in)["status"], "failed");
}
