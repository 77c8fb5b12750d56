// Scene reading: every class of bad input gives one line naming file, line and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "crownsph/error.hpp"
#include "crownsph/scene/scene.hpp"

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

TEST(Scene, TheKernelIsTheSplineUnlessAsked) {
  EXPECT_EQ(load_scene_text(kBase, "t.toml").kernel, KernelKind::cubic_spline);  // MODEL.md's
  EXPECT_EQ(load_scene_text(kBase, "t.toml", {"resolution.kernel=wendland_c2"}).kernel,
            KernelKind::wendland_c2);
}

TEST(Scene, UnknownKey) {
  EXPECT_EQ(error_of(replace(kBase, "c = 50.0\n", "c = 50.0\ncolour = 3\n")),
            "t.toml:4: fluid.colour: unknown key (see docs/scene-format.md)");
  EXPECT_EQ(error_of(kBase + "[bogus]\nx = 1\n"),
            "t.toml:19: bogus: unknown key (see docs/scene-format.md)");
  // A likely typo (at most two edits, fewer than half the letters) names the key it resembles.
  EXPECT_EQ(error_of(kBase + "[physics]\nalpa_pi = 0.1\n"),
            "t.toml:20: physics.alpa_pi: unknown key; did you mean physics.alpha_pi? (see "
            "docs/scene-format.md)");
  EXPECT_EQ(
      error_of(kBase + "[physics]\nsurface_tensoin = false\n"),
      "t.toml:20: physics.surface_tensoin: unknown key; did you mean physics.surface_tension? "
      "(see docs/scene-format.md)");
}

TEST(Scene, MeasuresDefaultToTheCrownWithAFilm) {
  const Scene film = load_scene_text(kBase, "t.toml");
  EXPECT_TRUE(film.output.crown);
  EXPECT_FALSE(film.output.drop || film.output.sheet);
  const Scene drop = load_scene_text(kBase, "t.toml", {"output.measures=[\"drop\", \"sheet\"]"});
  EXPECT_TRUE(drop.output.drop && drop.output.sheet);
  EXPECT_FALSE(drop.output.crown);
  EXPECT_EQ(error_of(kBase + "measures = [\"rim\"]\n"),
            "t.toml:19: output.measures: 'rim' is not one of: crown, drop, sheet");
  EXPECT_EQ(
      error_of(replace(kBase, "[film]\nthickness = 0.004\n", "") + "measures = [\"crown\"]\n"),
      "t.toml:17: output.measures: \"crown\" measures a crown rising from a [film]; this "
      "scene has none");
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
  EXPECT_EQ(error_of(replace(kBase, "d0 = 0.001\n", "d0 = 0.001\nkernel = \"quintic\"\n")),
            "t.toml:16: resolution.kernel: 'quintic' is not one of: cubic_spline, wendland_c2");
}

// The keys of the surface-tension variants retired by issue 47: each an error that names what
// replaced it, whatever the form, and the scene goes no further.
TEST(Scene, RetiredSurfaceKeysNameWhatReplacedThem) {
  const std::pair<std::string, std::string> cases[] = {
      {"curvature_smoothing = 2\n", "physics.curvature_smoothing: removed (docs/validation.md, "
                                     "\"Tried and dropped\"): csf smooths its curvature by six passes"},
      {"surface_delta = \"flat\"\n", "physics.surface_delta: removed"},
      {"normal_threshold = 0.03\n", "physics.normal_threshold: removed"},
      {"pair_share = \"gradient\"\n", "physics.pair_share: removed"},
      {"pair_calibration = \"virial\"\n", "physics.pair_calibration: removed"},
      {"tolman_correction = true\n", "physics.tolman_correction: removed"},
      {"bulk_core = 0.1\n", "physics.bulk_core: removed"},
      {"band_bulk_core = 0.9\n", "physics.band_bulk_core: removed"},
  };
  for (const auto& [physics, error] : cases)
    for (const char* form : {"stress", "csf", "pairwise"}) {
      const std::string text =
          kBase + "[physics]\nsurface_form = \"" + form + "\"\n" + physics;
      EXPECT_EQ(error_of(text).rfind("t.toml:21: " + error, 0), 0u) << form << ": " << physics
                                                                    << error_of(text);
    }
}

// Particle shifting and the wall model (issue 46): each bad value names its file, line and key.
TEST(Scene, ShiftingAndWallModelKeysAreChecked) {
  const std::pair<std::string, std::string> cases[] = {
      {"shifting = \"lind\"\n",
       "t.toml:20: physics.shifting: 'lind' is not one of: none, delta_plus"},
      {"shifting = \"delta_plus\"\nxsph = false\nshifting_coefficient = -1\n",
       "t.toml:22: physics.shifting_coefficient: must be a positive number, got -1"},
      {"shifting = \"delta_plus\"\nxsph = false\nshifting_speed = nan\n",
       "t.toml:22: physics.shifting_speed: must be a positive number, got nan"},
      {"shifting = \"delta_plus\"\n",
       "t.toml:20: physics.shifting: particle shifting replaces XSPH (9): set physics.xsph = "
       "false, or shifting = \"none\""},
      {"shifting_ale = false\n",
       "t.toml:20: physics.shifting_ale: not used by physics.shifting = \"none\""},
      {"wall_model = \"mdbc\"\n",
       "t.toml:20: physics.wall_model: 'mdbc' is not one of: paper, adami"},
  };
  for (const auto& [physics, error] : cases)
    EXPECT_EQ(error_of(kBase + "[physics]\n" + physics), error) << physics;
  // A wall velocity on a wall the domain does not have.
  EXPECT_EQ(error_of(replace(kBase, "walls = [\"bottom\"]",
                             "walls = [\"bottom\"]\ntop_velocity = [1.0, 0.0]")),
            "t.toml:14: domain.top_velocity: there is no top wall to move (domain.walls)");
  const std::string dry = replace(replace(kBase, "walls = [\"bottom\"]", "walls = []"),
                                  "[film]\nthickness = 0.004\n", "");
  EXPECT_EQ(error_of(dry, {"physics.wall_model=adami"}),
            "--set[1]:1: physics.wall_model: not used by a domain without walls");
}

// [[probe]] (pressure sensors): each error names its file, line and key.
TEST(Scene, ProbeKeysAreChecked) {
  const std::pair<std::string, std::string> cases[] = {
      {"[[probe]]\nat = [0.0, 0.0]\n",
       "t.toml:19: probe[0].name: missing required key (the probes.csv column)"},
      {"[[probe]]\nname = \"P 1\"\nat = [0.0, 0.0]\n",
       "t.toml:20: probe[0].name: use letters, digits and '_' only"},
      {"[[probe]]\nname = \"P1\"\nat = [0.0, 0.0]\n[[probe]]\nname = \"P1\"\nat = [0.0, 0.01]\n",
       "t.toml:23: probe[1].name: \"P1\" names two probes"},
      {"[[probe]]\nname = \"P1\"\n",
       "t.toml:19: probe[0].at: give either at = [x, y] or from and to"},
      {"[[probe]]\nname = \"P1\"\nfrom = [0.0, 0.0]\n",
       "t.toml:19: probe[0].to: give both from and to"},
      {"[[probe]]\nname = \"P1\"\nfrom = [0.0, 0.0]\nto = [0.0, 0.06]\n",
       "t.toml:22: probe[0].to: the point (0, 0.06) m is outside the domain"},
  };
  for (const auto& [probe, error] : cases) EXPECT_EQ(error_of(kBase + probe), error) << probe;
  EXPECT_EQ(error_of(kBase, {"output.probe_interval=1e-4"}),
            "--set[1]:1: output.probe_interval: the scene has no [[probe]] to sample");
  const Scene s = load_scene_text(kBase + "[[probe]]\nname = \"F\"\nat = [0.0, 0.0]\n", "t.toml");
  ASSERT_EQ(s.probes.size(), 1u);
  EXPECT_EQ(s.probes[0].from, s.probes[0].to);
  EXPECT_DOUBLE_EQ(s.output.probe_interval, 1e-5);  // end_time / 1000 by default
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

TEST(Scene, PairTensionWarnsOfSlowSound) {
  // rho0 c^2 d0 / sigma, kBase's d0 = 1 mm with water's sigma: 34 000 at c = 50 m/s; 13.7 at
  // c = 1 m/s, under the 24 below the least at which the square drop held (docs/validation.md
  // section 10).
  const std::string pairwise = replace(kBase, "c = 50.0", "c = 50.0\nsigma = 0.0728") +
                               "[physics]\nsurface_form = \"pairwise\"\n";
  EXPECT_TRUE(load_scene_text(pairwise, "t.toml").warnings.empty());
  const std::string slow = replace(pairwise, "c = 50.0", "c = 1.0");
  const Scene s = load_scene_text(slow, "t.toml");
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_EQ(s.warnings.back().rfind("physics.surface_form (t.toml:21): \"pairwise\" with rho0 "
                                    "c^2 d0 / sigma = 13.7, under 24",
                                    0),
            0u)
      << s.warnings.back();
  // The csf form carries the tension over three rows: no such warning (the one left is c
  // against the drop's speed).
  const Scene g = load_scene_text(replace(slow, "\"pairwise\"", "\"csf\""), "t.toml");
  EXPECT_EQ(g.warnings.size(), s.warnings.size() - 1);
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
  EXPECT_EQ(
      error_of(kBase, {"fluid.rhoo=1000"}),
      "--set[1]:1: fluid.rhoo: unknown key; did you mean fluid.rho0? (see docs/scene-format.md)");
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

// Issue 15, item 3: a key that the chosen method or a switched-off term does not read is an
// error, not a silent no-op; the message names the key's line and the choice that leaves it
// unused (docs/scene-format.md, "Keys each choice reads").
TEST(Scene, KeysTheChoicesDoNotReadAreRefused) {
  const std::string pc = kBase + "[integrator]\nmethod = \"pc\"\n";  // method on line 20
  EXPECT_EQ(error_of(pc + "table = \"FOO\"\n"),
            "t.toml:21: integrator.table: not used by integrator.method = \"pc\"");
  for (const char* key : {"mls_mode = \"hook\"", "controller = \"PI\"", "rtol = 1e-6"})
    EXPECT_NE(error_of(pc + key + "\n").find("not used by integrator.method = \"pc\""),
              std::string::npos)
        << key;
  const std::string cv = kBase + "[integrator]\nmethod = \"cvode-adams\"\n";
  EXPECT_EQ(error_of(cv + "dt = 1e-6\n"),
            "t.toml:21: integrator.dt: not used by integrator.method = \"cvode-adams\"");
  EXPECT_EQ(error_of(cv + "cfl = 0.2\n"),
            "t.toml:21: integrator.cfl: not used by integrator.method = \"cvode-adams\"");
  const std::string erk = kBase + "[integrator]\nmethod = \"arkode-erk\"\n";
  EXPECT_EQ(error_of(erk + "dt = 1e-5\nrtol = 1e-6\n"),
            "t.toml:22: integrator.rtol: not used by integrator.dt > 0 (a fixed step)");
  EXPECT_EQ(error_of(erk + "stability_limit = false\ncfl = 0.5\n"),
            "t.toml:22: integrator.cfl: not used by integrator.stability_limit = false");
  // What each method reads is accepted.
  EXPECT_EQ(error_of(erk + "table = \"HEUN_EULER_2_1_2\"\nrtol = 1e-6\ncontroller = \"PI\"\n"),
            "(no error)");
  EXPECT_EQ(error_of(cv + "rtol = 1e-6\nmax_order = 5\n"), "(no error)");
  // Terms that are off: their parameters are refused.
  const std::string phys = kBase + "[physics]\n";  // line 19
  EXPECT_EQ(error_of(phys + "xsph = false\nxsph_epsilon = 0.3\n"),
            "t.toml:21: physics.xsph_epsilon: not used by physics.xsph = false");
  EXPECT_EQ(error_of(phys + "mls = false\nmls_every = 5\n"),
            "t.toml:21: physics.mls_every: not used by physics.mls = false");
  EXPECT_EQ(error_of(phys + "artificial_viscosity = false\nalpha_pi = 0.1\n"),
            "t.toml:21: physics.alpha_pi: not used by physics.artificial_viscosity = false");
  // kBase has sigma = 0 and mu = 0: no surface tension and no viscosity to configure.
  EXPECT_EQ(error_of(phys + "surface_form = \"csf\"\n"),
            "t.toml:20: physics.surface_form: not used by surface tension with fluid.sigma = 0");
  EXPECT_EQ(error_of(phys + "deviatoric = \"2d\"\n"),
            "t.toml:20: physics.deviatoric: not used by viscosity with fluid.mu = 0");
}

// A method or switch chosen on the command line leaves the scene file's keys for other choices
// only warned about (a scene file can be run with another method); a key given on the command
// line that the choice ignores is still an error.
TEST(Scene, ChoicesOverriddenOnTheCommandLineWarnAboutTheFilesKeys) {
  const std::string pc = kBase + "[integrator]\nmethod = \"pc\"\ncfl = 0.2\n";
  const Scene s = load_scene_text(pc, "t.toml", {"integrator.method=cvode-adams"});
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0],
            "integrator.cfl (line 21) is not used by integrator.method = \"cvode-adams\": ignored");
  EXPECT_EQ(error_of(pc, {"integrator.method=cvode-adams", "integrator.dt=1e-6"}),
            "--set[2]:1: integrator.dt: not used by integrator.method = \"cvode-adams\"");
}

// Issue 15, item 2: a fixed step that would need more than limits.max_steps steps is refused
// before anything runs (1e-300 s ran for ever).
TEST(Scene, ImpossibleFixedStepsAreRefused) {
  EXPECT_EQ(error_of(kBase, {"integrator.dt=1e-300"}),
            "--set[1]:1: integrator.dt: a fixed step of 1e-300 s needs ~1e+298 steps to reach "
            "output.end_time = 0.01 s, above limits.max_steps = 1e+09");
  // 0.01 s / 1e-7 s = 1e5 steps: refused under a limit of 1e4, accepted under the default.
  EXPECT_NE(error_of(kBase, {"integrator.dt=1e-7", "limits.max_steps=1e4"}).find("1e+05 steps"),
            std::string::npos);
  EXPECT_EQ(error_of(kBase, {"integrator.dt=1e-7"}), "(no error)");
  EXPECT_EQ(error_of(kBase, {"limits.max_steps=0"}),
            "--set[1]:1: limits.max_steps: must be a positive number, got 0");
}

// Issue 15, item 4: errors raised after the reading name the key's own line, or its table's
// when the key is absent (the memory limit said line 0).
TEST(Scene, PlacesAreRealLines) {
  const Scene s = load_scene_text(kBase + "[limits]\nmax_memory_gb = 2\n", "t.toml",
                                  {"integrator.method=arkode-erk", "integrator.table=FOO"});
  EXPECT_EQ(s.place_of("limits.max_memory_gb").line, 20);
  EXPECT_EQ(s.place_of("limits.max_particles").line, 19);  // absent: its table [limits]
  EXPECT_EQ(s.place_of("physics.mls").file, "t.toml");     // absent table: the file's top
  EXPECT_EQ(s.place_of("physics.mls").line, 1);
  EXPECT_EQ(s.place_of("output.end_time").line, 17);
  EXPECT_EQ(s.place_of("integrator.table").file, "--set[2]");
  try {
    s.fail("limits.max_memory_gb", "the run needs more");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "t.toml:20: limits.max_memory_gb: the run needs more");
  }
}

// Moving walls: only a wall that exists, sliding along itself.
TEST(Scene, WallVelocities) {
  const std::string base = replace(kBase, "walls = [\"bottom\"]\n", "walls = [\"bottom\"]\n");
  EXPECT_EQ(error_of(base, {"domain.bottom_velocity=[0.1, 0.0]"}), "(no error)");
  EXPECT_EQ(error_of(base, {"domain.top_velocity=[0.1, 0.0]"}),
            "--set[1]:1: domain.top_velocity: there is no top wall to move (domain.walls)");
  EXPECT_EQ(error_of(base, {"domain.bottom_velocity=[0.1, 0.2]"}),
            "--set[1]:1: domain.bottom_velocity: a wall slides along itself: the normal component "
            "must be 0");
}

// MLS at fixed times (issue 17): its key's checks.
TEST(Scene, MlsIntervalInput) {
  const std::string phys = kBase + "[physics]\n";  // line 19
  EXPECT_EQ(error_of(phys + "mls_every = 10\nmls_interval = 1e-4\n"),
            "t.toml:21: physics.mls_interval: give either physics.mls_every (line 20, steps) or "
            "physics.mls_interval (line 21, seconds), not both");
  EXPECT_EQ(error_of(phys + "mls_interval = 0.0\n"),
            "t.toml:20: physics.mls_interval: must be a positive number, got 0");
  EXPECT_EQ(error_of(phys + "mls_interval = nan\n"),
            "t.toml:20: physics.mls_interval: must be a positive number, got nan");
  EXPECT_EQ(error_of(phys + "mls = false\nmls_interval = 1e-4\n"),
            "t.toml:21: physics.mls_interval: not used by physics.mls = false");
  EXPECT_EQ(error_of(phys + "mls_interval = 1e-4\n",
                     {"integrator.method=arkode-erk", "integrator.mls_mode=reset"}),
            "--set[2]:1: integrator.mls_mode: not used by physics.mls_interval (MLS at fixed "
            "times restarts every method)");
  EXPECT_DOUBLE_EQ(load_scene_text(phys + "mls_interval = 1e-4\n", "t.toml").physics.mls_interval,
                   1e-4);
}

// The wall repulsion's keys (src/terms/wall_repulsion.cpp).
TEST(Scene, WallRepulsionInput) {
  const std::string phys = kBase + "[physics]\n";  // line 19
  EXPECT_EQ(error_of(phys + "wall_repulsion_range = 2.0\n"),
            "t.toml:20: physics.wall_repulsion_range: must lie in [0.05, 1], got 2");
  EXPECT_EQ(error_of(phys + "wall_repulsion = false\nwall_repulsion_range = 0.4\n"),
            "t.toml:21: physics.wall_repulsion_range: not used by physics.wall_repulsion = false");
  EXPECT_TRUE(load_scene_text(phys, "t.toml").term_on("wall_repulsion"));  // walls: on
}

TEST(Scene, WallTensionCoverInput) {
  const std::string phys = kBase + "[physics]\n";  // line 19
  EXPECT_EQ(error_of(phys + "wall_tension_cover = 1.0\n"),
            "t.toml:20: physics.wall_tension_cover: must lie in [0, 1), got 1");
  EXPECT_EQ(error_of(phys + "wall_tension_cover = nan\n"),
            "t.toml:20: physics.wall_tension_cover: must lie in [0, 1), got nan");
  EXPECT_EQ(error_of(phys + "wall_tension = false\nwall_tension_cover = 0.5\n"),
            "t.toml:21: physics.wall_tension_cover: not used by physics.wall_tension = false");
  EXPECT_EQ(error_of(phys + "wall_tension_cover = -0.1\n"),
            "t.toml:20: physics.wall_tension_cover: must lie in [0, 1), got -0.1");
  EXPECT_EQ(
      load_scene_text(phys + "wall_tension_cover = 0.8\n", "t.toml").physics.wall_tension_cover,
      0.8);
  // 0.5 by default; 0 gives MODEL.md's walls.
  EXPECT_EQ(load_scene_text(phys, "t.toml").physics.wall_tension_cover, 0.5);
  EXPECT_EQ(load_scene_text(phys + "wall_tension_cover = 0\n", "t.toml").physics.wall_tension_cover,
            0.0);
}

// delta-SPH's keys (issue 17).
TEST(Scene, DensityDiffusionInput) {
  const std::string phys = kBase + "[physics]\n";  // line 19
  EXPECT_EQ(error_of(phys + "density_diffusion = \"fast\"\n"),
            "t.toml:20: physics.density_diffusion: 'fast' is not one of: none, molteni, antuono, "
            "fourtakas");
  EXPECT_EQ(error_of(phys + "density_diffusion = \"molteni\"\ndelta = 1.5\n"),
            "t.toml:21: physics.delta: must lie in [0, 1], got 1.5");
  EXPECT_EQ(error_of(phys + "density_diffusion = \"molteni\"\ndelta = nan\n"),
            "t.toml:21: physics.delta: must lie in [0, 1], got nan");
  EXPECT_EQ(error_of(phys + "density_diffusion = \"molteni\"\nmls = true\n"),
            "t.toml:21: physics.mls: density_diffusion replaces the MLS re-initialisation: not "
            "both");
  EXPECT_EQ(error_of(phys + "delta = 0.2\n"),
            "t.toml:20: physics.delta: not used by physics.density_diffusion = \"none\"");
  const Scene s = load_scene_text(phys + "density_diffusion = \"fourtakas\"\n", "t.toml");
  EXPECT_FALSE(s.physics.mls);  // delta-SPH turns MLS off
  EXPECT_TRUE(s.term_on("density_diffusion"));
  EXPECT_FALSE(load_scene_text(phys, "t.toml").term_on("density_diffusion"));  // "none"
}

// The cache of compare/sweep.py is keyed on this form: it must not see comments, layout, key
// order or the spelling of a number, and must see every value.
TEST(Scene, CanonicalFormIsTheContentOnly) {
  const std::string a = "# a comment\n[fluid]\nrho0 = 1000.0\nc = 50.0\n[drop]\ndiameter = 0.01\n";
  const std::string b =
      "[drop]\ndiameter = 1e-2   # the same number\n[fluid]\nc = 50.0\nrho0 = 1e3\n";
  EXPECT_EQ(canonical_scene(a), canonical_scene(b));
  EXPECT_EQ(canonical_scene(a), "drop.diameter = 0.01\nfluid.c = 50.0\nfluid.rho0 = 1000.0\n");
  EXPECT_NE(canonical_scene(a),
            canonical_scene("[fluid]\nrho0 = 1000.0\nc = 50.5\n[drop]\ndiameter = 0.01\n"));
  // An override lands in the merged text that the canonical form is taken of.
  const Scene s = load_scene_text(kBase, "base", {"fluid.c=60"});
  EXPECT_NE(canonical_scene(s.source).find("fluid.c = 60"), std::string::npos);
}

// Issue 18: each paper scene ships beside a copy with the pair surface tension; the copy must stay
// the same scene in every other key, so that the two compare one model (docs/reproduction.md).
TEST(Scene, PairTensionPaperScenesDifferOnlyInTheSurfaceForm) {
  auto lines = [](const std::string& name) {
    std::ifstream in(std::string(CROWNSPH_SOURCE_DIR) + "/cases/" + name + ".toml");
    std::stringstream text;
    text << in.rdbuf();
    std::set<std::string> out;
    std::istringstream canon(canonical_scene(text.str()));
    for (std::string l; std::getline(canon, l);)
      if (l.rfind("title = ", 0) != 0) out.insert(l);
    return out;
  };
  for (const std::string base :
       {"paper_case1", "paper_case1_coarse", "paper_case2", "paper_case2_coarse"}) {
    std::set<std::string> st = lines(base + "_st");
    ASSERT_EQ(st.erase("physics.surface_form = \"pairwise\""), 1u) << base;
    EXPECT_EQ(st, lines(base)) << base;
    EXPECT_FALSE(lines(base).empty()) << base;
  }
}

// Every key the reader asks for, over every shipped scene, has its row in docs/scene-format.md
// (a "## `[table]`" section, a "| `key` |" row; the first cell may name several keys).
TEST(Scene, EveryKeyReadIsDocumented) {
  const std::string root = CROWNSPH_SOURCE_DIR;
  std::ifstream doc(root + "/docs/scene-format.md");
  ASSERT_TRUE(doc) << "docs/scene-format.md";
  std::set<std::string> documented;
  std::string line, table;
  auto ticked = [](const std::string& text) {  // the `...` spans of a text
    std::vector<std::string> out;
    for (std::size_t a = text.find('`'); a != std::string::npos; a = text.find('`', a + 1)) {
      const std::size_t b = text.find('`', a + 1);
      if (b == std::string::npos) break;
      out.push_back(text.substr(a + 1, b - a - 1));
      a = b;
    }
    return out;
  };
  while (std::getline(doc, line)) {
    if (line.rfind("## `", 0) == 0) {
      std::string name = ticked(line).front();
      name.erase(std::remove(name.begin(), name.end(), '['), name.end());
      name.erase(std::remove(name.begin(), name.end(), ']'), name.end());
      const bool is_table = line.find("`[") != std::string::npos;
      table = is_table ? name + "." : "";
      documented.insert(name);  // a table asked for and absent ([[block]] in a scene without)
    } else if (line.rfind("| `", 0) == 0) {
      for (const auto& key : ticked(line.substr(0, line.find('|', 1))))
        documented.insert(table + key);
    }
  }
  std::set<std::string> read;
  for (const auto& e : std::filesystem::directory_iterator(root + "/cases"))
    if (e.path().extension() == ".toml")
      for (const auto& k : load_scene(e.path().string()).keys_read) read.insert(k);
  ASSERT_GT(read.size(), 50u);  // the reader asks for each key it knows, given or not (90 here)
  for (const auto& k : read) EXPECT_TRUE(documented.count(k)) << k << " is read but not documented";
}
