// Scene reading: every class of bad input gives one line naming file, line and key.
#include <gtest/gtest.h>

#include <regex>

#include "crownsph/error.hpp"
#include "crownsph/scene.hpp"

using namespace crownsph;

namespace {

// Line numbers below refer to this text (line 1 is "[fluid]").
const std::string kBase = R"([fluid]
rho0 = 1000.0
c = 50.0
[drop]
diameter = 0.01
speed = 1.0
[film]
thickness = 0.004
[domain]
x_min = -0.05
x_max = 0.05
y_max = 0.05
walls = ["bottom"]
[resolution]
d0 = 0.001
[output]
end_time = 0.01
interval = 0.001
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_scene_text(text, "t.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Scene, BaseSceneLoadsWithDerivedValues) {
  const Scene s = load_scene_text(kBase, "t.toml");
  EXPECT_DOUBLE_EQ(s.drop.velocity[1], -1.0);
  // Film: round(0.004/0.001) = 4 rows, top row at y = 0.004; drop centre one d0 above it plus R.
  EXPECT_NEAR(s.drop.center[1], 0.004 + 0.001 + 0.005, 1e-15);
  EXPECT_DOUBLE_EQ(s.derived.h, 0.0015);
  EXPECT_EQ(s.output.times.size(), 10u);
  EXPECT_DOUBLE_EQ(s.output.times.back(), 0.01);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(Scene, UnknownKey) {
  EXPECT_EQ(error_of(replace(kBase, "c = 50.0\n", "c = 50.0\ncolour = 3\n")),
            "t.toml:4: fluid.colour: unknown key (see docs/scene-format.md)");
  EXPECT_EQ(error_of(kBase + "[bogus]\nx = 1\n"),
            "t.toml:19: bogus: unknown key (see docs/scene-format.md)");
}

TEST(Scene, MissingKey) {
  EXPECT_EQ(error_of(replace(kBase, "diameter = 0.01\n", "")),
            "t.toml:4: drop.diameter: missing required key");
  EXPECT_EQ(error_of(replace(kBase, "end_time = 0.01\n", "")),
            "t.toml:16: output.end_time: missing required key");
}

TEST(Scene, WrongType) {
  EXPECT_EQ(error_of(replace(kBase, "diameter = 0.01", "diameter = \"big\"")),
            "t.toml:5: drop.diameter: expected a number, got \"big\"");
  EXPECT_EQ(error_of(replace(kBase, "walls = [\"bottom\"]", "walls = \"bottom\"")),
            "t.toml:13: domain.walls: expected an array of strings");
}

TEST(Scene, ImpossibleValues) {
  EXPECT_EQ(error_of(replace(kBase, "diameter = 0.01", "diameter = -0.01")),
            "t.toml:5: drop.diameter: must be a positive number, got -0.01");
  EXPECT_EQ(error_of(replace(kBase, "d0 = 0.001\n", "d0 = 0.001\nh_over_d0 = 0.8\n")),
            "t.toml:16: resolution.h_over_d0: must be >= 1, got 0.8");
  // The curvature is smoothed in the csf form only: asking for it with the stress form (7),
  // where there is no curvature, is a mistake, not a no-op.
  EXPECT_EQ(
      error_of(kBase + "[physics]\ncurvature_smoothing = 2\n"),
      "t.toml:20: physics.curvature_smoothing: not used by physics.surface_form = \"stress\"");
  EXPECT_EQ(error_of(kBase + "[physics]\nnormal_threshold = 0.0\n"),
            "t.toml:20: physics.normal_threshold: must be a positive number, got 0");
}

TEST(Scene, DropOverlapsFilmOrWall) {
  EXPECT_EQ(error_of(replace(kBase, "speed = 1.0\n", "speed = 1.0\ncenter = [0.0, 0.008]\n")),
            "t.toml:7: drop.center: the drop overlaps the film");
  const std::string walled = replace(kBase, "walls = [\"bottom\"]", "walls = [\"tank\"]");
  EXPECT_EQ(error_of(replace(walled, "speed = 1.0\n", "speed = 1.0\ncenter = [0.046, 0.03]\n")),
            "t.toml:7: drop.center: the drop overlaps a wall");
}

TEST(Scene, FilmThinnerThanOneSpacing) {
  EXPECT_EQ(
      error_of(replace(kBase, "thickness = 0.004", "thickness = 0.0005")),
      "t.toml:8: film.thickness: film 0.0005 m is thinner than one particle spacing d0 = 0.001 m");
}

TEST(Scene, EndTimeBeforeFirstOutput) {
  EXPECT_EQ(error_of(replace(kBase, "interval = 0.001", "times = [0.02]")),
            "t.toml:17: output.end_time: end time 0.01 s is before the first output 0.02 s");
  EXPECT_EQ(error_of(replace(kBase, "interval = 0.001", "interval = 0.05")),
            "t.toml:17: output.end_time: end time 0.01 s is before the first output 0.05 s");
}

TEST(Scene, SyntaxErrorNamesTheLine) {
  const std::string e = error_of(replace(kBase, "d0 = 0.001", "d0 = = 0.001"));
  EXPECT_TRUE(std::regex_search(e, std::regex("^t\\.toml:15: \\(syntax\\): "))) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
}

TEST(Scene, SuspiciousValuesWarnOnce) {
  const Scene s = load_scene_text(replace(kBase, "c = 50.0", "c = 5.0"), "t.toml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("under 10x the reference speed"), std::string::npos);
  const Scene t =
      load_scene_text(replace(kBase, "thickness = 0.004", "thickness = 0.003"), "t.toml");
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0], "film has only 3 particle rows (fewer than 4)");
}

TEST(Scene, OverridesFromTheCommandLine) {
  const Scene s = load_scene_text(
      kBase, "t.toml",
      {"integrator.rtol=1e-6", "integrator.method=arkode-erk", "resolution.d0=5e-4"});
  EXPECT_DOUBLE_EQ(s.integrator.rtol, 1e-6);
  EXPECT_EQ(s.integrator.method, "arkode-erk");
  EXPECT_DOUBLE_EQ(s.d0, 5e-4);
  EXPECT_EQ(error_of(kBase, {"fluid.rho0=dense"}),
            "--set[1]:1: fluid.rho0: expected a number, got \"dense\"");
  EXPECT_EQ(error_of(kBase, {"fluid.rhoo=1000"}),
            "--set[1]:1: fluid.rhoo: unknown key (see docs/scene-format.md)");
  EXPECT_EQ(error_of(kBase, {"noequals"}),
            "--set[1]:1: noequals: expected KEY=VALUE, e.g. integrator.rtol=1e-6");
}

TEST(Scene, PaperGroupsGiveDimensionalValues) {
  std::string t = replace(kBase, "speed = 1.0\n", "");
  t = replace(t, "thickness = 0.004\n", "");
  t = replace(t, "c = 50.0\n", "sigma = 0.0652\nc_over_U = 20\n");
  t = "[paper]\nWe = 2010\nH_star = 0.5\n" + replace(t, "rho0 = 1000.0", "rho0 = 1200.0");
  t = replace(t, "diameter = 0.01", "diameter = 4.2e-3");
  const Scene s = load_scene_text(t, "t.toml");
  EXPECT_NEAR(-s.drop.velocity[1], 5.0992, 1e-4);  // sqrt(2010 * 0.0652 / (1200 * 4.2e-3))
  EXPECT_NEAR(s.film.thickness, 2.1e-3, 1e-15);
  EXPECT_NEAR(s.fluid.c, 20 * 5.0992, 2e-3);
  EXPECT_NEAR(s.derived.We, 2010, 1e-9);
}

TEST(Scene, OverridingOutputTimesReplacesTheOtherForm) {
  // The file gives an interval; --set output.times replaces it, and --set output.interval
  // replaces a times list again (the two keys would otherwise be rejected together).
  const Scene a = load_scene_text(kBase, "t.toml", {"output.times=[0.002, 0.005]"});
  ASSERT_EQ(a.output.times.size(), 3u);  // the two times and end_time
  EXPECT_DOUBLE_EQ(a.output.times[0], 0.002);
  const Scene b =
      load_scene_text(kBase, "t.toml", {"output.times=[0.002, 0.005]", "output.interval=0.005"});
  EXPECT_EQ(b.output.times.size(), 2u);
  EXPECT_DOUBLE_EQ(b.output.times[0], 0.005);
}
