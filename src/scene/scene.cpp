// Scene files: TOML -> validated Scene. Units are SI throughout (docs/scene-format.md).
#include "crownsph/scene/scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "crownsph/error.hpp"
#include "crownsph/scene/term_keys.hpp"
#include "toml_reader.hpp"

namespace crownsph {

using scene_detail::TableReader;

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

void positive(TableReader& t, const std::string& key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) t.fail(key, "must be a positive number, got " + fmt(v));
}

void non_negative(TableReader& t, const std::string& key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) t.fail(key, "must be >= 0, got " + fmt(v));
}

void one_of(TableReader& t, const std::string& key, const std::string& v,
            const std::vector<std::string>& allowed) {
  std::string list;
  for (const std::string& a : allowed) {
    if (v == a) return;
    list += (list.empty() ? "" : ", ") + a;
  }
  t.fail(key, "'" + v + "' is not one of: " + list);
}

struct Paper {  // the paper's dimensionless groups, when a scene uses them
  double We = 0, H_star = 0, Oh = 0;
};

Paper read_paper(TableReader& t) {
  Paper p;
  p.We = t.number("We", 0.0);
  p.H_star = t.number("H_star", 0.0);
  p.Oh = t.number("Oh", 0.0);
  if (t.has("We")) positive(t, "We", p.We);
  if (t.has("H_star")) positive(t, "H_star", p.H_star);
  if (t.has("Oh")) positive(t, "Oh", p.Oh);
  return p;
}

void read_fluid(TableReader& t, Scene& s, const Paper& paper, TableReader& paper_t) {
  auto& f = s.fluid;
  f.rho0 = t.number("rho0", f.rho0);
  positive(t, "rho0", f.rho0);
  f.sigma = t.number("sigma", 0.0);
  non_negative(t, "sigma", f.sigma);
  if (t.has("gravity") && !t.number_like("gravity")) {  // [gx, gy]: a body force along x too
    const auto g = t.pair("gravity", {0.0, f.gravity});
    f.gravity_x = g[0];
    f.gravity = g[1];
  } else {
    f.gravity = t.number("gravity", f.gravity);
  }
  if (paper.Oh > 0) {
    if (t.has("mu")) paper_t.fail("Oh", "give either paper.Oh or fluid.mu, not both");
  } else {
    f.mu = t.number("mu", 0.0);
    non_negative(t, "mu", f.mu);
  }
}

void read_drop(TableReader& t, Scene& s, const Paper& paper, TableReader& paper_t) {
  auto& d = s.drop;
  d.present = t.present();
  if (!d.present) {
    if (paper.We > 0) paper_t.fail("We", "paper.We needs a [drop]");
    return;
  }
  d.diameter = t.number("diameter");
  positive(t, "diameter", d.diameter);
  d.center[0] = 0.0;
  if (t.has("center")) {
    d.center = t.pair("center", d.center);
    d.center_y_given = true;
  }
  const bool has_speed = t.has("speed"), has_vel = t.has("velocity");
  if (has_speed && has_vel) t.fail("speed", "give either drop.speed or drop.velocity, not both");
  if (paper.We > 0 && (has_speed || has_vel))
    paper_t.fail("We", "give either paper.We or the drop's speed, not both");
  if (has_speed) {
    const double u = t.number("speed");
    non_negative(t, "speed", u);
    d.velocity = {0.0, -u};
  }
  if (has_vel) d.velocity = t.pair("velocity", d.velocity);
  d.velocity_gradient = t.matrix2("velocity_gradient", d.velocity_gradient);
  d.center_pressure = t.number("center_pressure", 0.0);
}

void read_film(TableReader& t, Scene& s, const Paper& paper, TableReader& paper_t) {
  s.film.present = t.present();
  if (!s.film.present) {
    if (paper.H_star > 0) paper_t.fail("H_star", "paper.H_star needs a [film]");
    return;
  }
  if (paper.H_star > 0) {
    if (t.has("thickness"))
      paper_t.fail("H_star", "give either paper.H_star or film.thickness, not both");
    return;
  }
  s.film.thickness = t.number("thickness");
  positive(t, "thickness", s.film.thickness);
}

void read_blocks(TableReader& root, Scene& s) {
  for (TableReader* b : root.array_of_tables("block")) {
    BlockSpec blk;
    blk.corner = b->pair("corner", {0, 0});
    if (!b->has("size")) b->fail("size", "missing required key");
    blk.size = b->pair("size", {0, 0});
    if (!(blk.size[0] > 0 && blk.size[1] > 0)) b->fail("size", "width and height must be positive");
    blk.velocity = b->pair("velocity", blk.velocity);
    blk.hydrostatic = b->boolean("hydrostatic", blk.hydrostatic);
    blk.taylor_green = b->number("taylor_green", 0.0);
    if (b->has("taylor_green")) {
      positive(*b, "taylor_green", blk.taylor_green);
      if (blk.size[0] != blk.size[1])
        b->fail("taylor_green",
                "the vortex's period is the block's size: the block must be square");
      if (b->has("velocity") || b->has("hydrostatic"))
        b->fail("taylor_green",
                "sets the velocity and density itself: give neither velocity nor "
                "hydrostatic");
    }
    blk.line = b->line_of("size");
    s.blocks.push_back(blk);
  }
}

void read_domain(TableReader& t, Scene& s) {
  auto& d = s.domain;
  d.x_min = t.number("x_min");
  d.x_max = t.number("x_max");
  d.y_min = t.number("y_min", 0.0);
  d.y_max = t.number("y_max");
  if (!(d.x_max > d.x_min)) t.fail("x_max", "must be greater than x_min");
  if (!(d.y_max > d.y_min)) t.fail("y_max", "must be greater than y_min");
  for (const auto& w : t.strings("walls")) {
    if (w == "bottom")
      d.wall_bottom = true;
    else if (w == "left")
      d.wall_left = true;
    else if (w == "right")
      d.wall_right = true;
    else if (w == "top")
      d.wall_top = true;
    else if (w == "tank")
      d.wall_bottom = d.wall_left = d.wall_right = true;
    else
      t.fail("walls", "'" + w + "' is not one of: bottom, left, right, top, tank");
  }
  const std::string geometry = t.string("geometry", "planar");
  if (geometry != "planar" && geometry != "axisymmetric")
    t.fail("geometry", "'" + geometry + "' is not one of: planar, axisymmetric");
  d.axisymmetric = geometry == "axisymmetric";
  d.symmetry_plane = t.boolean("symmetry_plane", d.axisymmetric);
  if (d.axisymmetric) {  // the axis r = 0 is mirrored as a symmetry plane is
    if (!d.symmetry_plane)
      t.fail("symmetry_plane", "an axisymmetric scene mirrors its axis: leave this out");
    if (d.x_min != 0.0) t.fail("x_min", "must be 0 in an axisymmetric scene (x is the radius r)");
    if (d.wall_left)
      t.fail("walls",
             "the axis r = 0 is not a wall: remove \"left\" (\"tank\": \"bottom\", \"right\")");
  } else if (d.symmetry_plane) {
    if (d.x_min != 0.0) t.fail("x_min", "must be 0 with a symmetry plane (the plane is x = 0)");
    if (d.wall_left) t.fail("walls", "a left wall and a symmetry plane exclude each other");
  }
  for (const auto& a : t.strings("periodic")) {
    if (a == "x")
      d.periodic_x = true;
    else if (a == "y")
      d.periodic_y = true;
    else
      t.fail("periodic", "'" + a + "' is not one of: x, y");
  }
  if (d.periodic_x && (d.wall_left || d.wall_right))
    t.fail("periodic", "a periodic x has no side walls: remove \"left\" and \"right\" from walls");
  if (d.periodic_y && (d.wall_bottom || d.wall_top))
    t.fail("periodic", "a periodic y has no bottom or top wall: remove them from walls");
  if (d.periodic_x && d.axisymmetric)
    t.fail("periodic", "an axisymmetric scene's x is the radius: it cannot be periodic");
  if (d.periodic_x && d.symmetry_plane)
    t.fail("periodic", "a periodic x and a symmetry plane exclude each other");
  struct Side {
    const char* key;
    bool wall;
    std::array<double, 2>* v;
    int normal;  // the velocity component that must be 0: a wall slides along itself
  };
  for (const Side& w : {Side{"bottom_velocity", d.wall_bottom, &d.bottom_velocity, 1},
                        Side{"top_velocity", d.wall_top, &d.top_velocity, 1},
                        Side{"left_velocity", d.wall_left, &d.left_velocity, 0},
                        Side{"right_velocity", d.wall_right, &d.right_velocity, 0}}) {
    if (!t.has(w.key)) continue;
    *w.v = t.pair(w.key, {0, 0});
    if (!w.wall)
      t.fail(w.key, "there is no " + std::string(w.key).substr(0, std::string(w.key).find('_')) +
                        " wall to move (domain.walls)");
    if ((*w.v)[w.normal] != 0.0)
      t.fail(w.key, "a wall slides along itself: the normal component must be 0");
    if (!std::isfinite((*w.v)[0]) || !std::isfinite((*w.v)[1])) t.fail(w.key, "must be finite");
  }
}

// A periodic length must hold a whole number of lattice columns (rows), so that the lattice
// continues across the seam, and at least two kernel supports, so that no particle sees itself.
void check_periodic(Scene& s, TableReader& t) {
  const auto& d = s.domain;
  const double support = 2.0 * s.h_over_d0 * s.d0;
  for (int axis = 0; axis < 2; ++axis) {
    if (!(axis == 0 ? d.periodic_x : d.periodic_y)) continue;
    const double lo = axis == 0 ? d.x_min : d.y_min, hi = axis == 0 ? d.x_max : d.y_max;
    const std::string name = axis == 0 ? "x" : "y";
    if (hi - lo < 2.0 * support)
      t.fail("periodic", "the periodic length in " + name + ", " + fmt(hi - lo) +
                             " m, is shorter than two kernel supports (" + fmt(2.0 * support) +
                             " m)");
    for (const double v : {lo / s.d0, (hi - lo) / s.d0})
      if (std::abs(v - std::round(v)) > 1e-6)
        t.fail("periodic", "the periodic " + name + " range [" + fmt(lo) + ", " + fmt(hi) +
                               "] m must start and span whole multiples of d0 = " + fmt(s.d0) +
                               " m");
  }
}

void read_resolution(TableReader& t, Scene& s) {
  s.d0 = t.number("d0");
  positive(t, "d0", s.d0);
  s.h_over_d0 = t.number("h_over_d0", 1.5);
  if (!(s.h_over_d0 >= 1.0)) t.fail("h_over_d0", "must be >= 1, got " + fmt(s.h_over_d0));
  const std::string kernel = t.string("kernel", kernel_name(s.kernel));
  std::vector<std::string> names;
  for (KernelKind k : kKernelKinds) {
    names.push_back(kernel_name(k));
    if (kernel == names.back()) s.kernel = k;
  }
  one_of(t, "kernel", kernel, names);
}

// The terms read their own keys (term_keys.hpp); then the model's own switches and MLS.
void read_physics(TableReader& t, Scene& s) {
  KeyReader keys(t, s);
  std::string replaces_mls;  // the term that corrects the density instead of MLS
  for (const TermType* type : term_types()) {
    s.terms.push_back({type, type->read(keys), false});
    if (s.terms.back().settings->replaces_mls) replaces_mls = type->name;
  }
  auto& p = s.physics;
  p.pressure = t.boolean("pressure", p.pressure);
  p.gravity = t.boolean("gravity", p.gravity);
  // delta-SPH and MLS both correct the density; together they would model it twice, and MLS
  // every K steps would break the ODE that delta-SPH keeps. So delta-SPH turns MLS off.
  p.mls = t.boolean("mls", replaces_mls.empty());
  if (!replaces_mls.empty() && p.mls)
    t.fail("mls", replaces_mls + " replaces the MLS re-initialisation: not both");
  p.mls_every = t.integer("mls_every", p.mls_every);
  if (p.mls_every < 1) t.fail("mls_every", "must be >= 1");
  if (t.has("mls_interval")) {
    if (t.has("mls_every"))
      t.fail("mls_interval",
             "give either physics.mls_every (line " + std::to_string(t.line_of("mls_every")) +
                 ", steps) or physics.mls_interval (line " +
                 std::to_string(t.line_of("mls_interval")) + ", seconds), not both");
    p.mls_interval = t.number("mls_interval");
    positive(t, "mls_interval", p.mls_interval);
  }
  p.wall_tension = t.boolean("wall_tension", p.wall_tension);
  p.wall_model = t.string("wall_model", p.wall_model);
  one_of(t, "wall_model", p.wall_model, wall_model_names());
  if (t.has("wall_tension_cover")) {
    p.wall_tension_cover = t.number("wall_tension_cover");
    if (!(p.wall_tension_cover >= 0 && p.wall_tension_cover < 1))
      t.fail("wall_tension_cover", "must lie in [0, 1), got " + fmt(p.wall_tension_cover));
  }
}

void read_integrator(TableReader& t, Scene& s) {
  auto& i = s.integrator;
  i.method = t.string("method", i.method);
  one_of(t, "method", i.method, {"pc", "arkode-erk", "cvode-adams"});
  i.table = t.string("table", i.table);
  i.controller = t.string("controller", i.controller);
  one_of(t, "controller", i.controller, {"PID", "PI", "I", "Gustafsson"});
  i.rtol = t.number("rtol", i.rtol);
  positive(t, "rtol", i.rtol);
  i.atol_scale = t.number("atol_scale", i.atol_scale);
  positive(t, "atol_scale", i.atol_scale);
  i.dt = t.number("dt", i.dt);
  non_negative(t, "dt", i.dt);
  i.cfl = t.number("cfl", i.cfl);
  positive(t, "cfl", i.cfl);
  i.force_coeff = t.number("force_coeff", i.force_coeff);
  i.viscous_coeff = t.number("viscous_coeff", i.viscous_coeff);
  i.capillary_coeff = t.number("capillary_coeff", i.capillary_coeff);
  positive(t, "force_coeff", i.force_coeff);
  positive(t, "viscous_coeff", i.viscous_coeff);
  positive(t, "capillary_coeff", i.capillary_coeff);
  i.stability_limit = t.boolean("stability_limit", i.stability_limit);
  i.max_order = t.integer("max_order", i.max_order);
  if (i.max_order < 1 || i.max_order > 12) t.fail("max_order", "must lie in 1..12");
  i.mls_mode = t.string("mls_mode", i.mls_mode);
  one_of(t, "mls_mode", i.mls_mode, {"hook", "reset"});
  i.step_log = t.boolean("step_log", i.step_log);
}

void read_output(TableReader& t, Scene& s) {
  auto& o = s.output;
  o.end_time = t.number("end_time");
  positive(t, "end_time", o.end_time);
  if (t.has("times") && t.has("interval"))
    t.fail("interval", "give either output.times or output.interval");
  if (t.has("times")) {
    o.times = t.numbers("times");
    if (o.times.empty()) t.fail("times", "must hold at least one time");
    for (std::size_t k = 0; k < o.times.size(); ++k) {
      if (!(o.times[k] > 0))
        t.fail("times", "output times must be positive (t = 0 is always written)");
      if (k > 0 && !(o.times[k] > o.times[k - 1])) t.fail("times", "output times must increase");
    }
    if (o.times.front() > o.end_time)
      t.fail("end_time", "end time " + fmt(o.end_time) + " s is before the first output " +
                             fmt(o.times.front()) + " s");
    if (o.times.back() > o.end_time * (1 + 1e-12))
      t.fail("times", "output time " + fmt(o.times.back()) + " s is after end_time");
  } else {
    const double dt = t.number("interval", o.end_time);
    positive(t, "interval", dt);
    if (dt > o.end_time * (1 + 1e-12))
      t.fail("end_time",
             "end time " + fmt(o.end_time) + " s is before the first output " + fmt(dt) + " s");
    const double frames = std::floor(o.end_time / dt * (1 + 1e-12));  // compared before any cast
    if (!(frames <= 100000)) t.fail("interval", "more than 100000 output frames");
    for (long k = 1; k <= static_cast<long>(frames); ++k)
      o.times.push_back(std::min(k * dt, o.end_time));
  }
  if (o.times.empty() || o.times.back() < o.end_time * (1 - 1e-12)) o.times.push_back(o.end_time);
  o.times.back() = o.end_time;
  o.probe_interval = t.number("probe_interval", o.end_time / 1000);
  positive(t, "probe_interval", o.probe_interval);
  const auto measures = t.has("measures") ? t.strings("measures")
                        : s.film.present  ? std::vector<std::string>{"crown"}
                                          : std::vector<std::string>{};
  for (const auto& m : measures) {
    if (m != "crown" && m != "drop" && m != "sheet")
      t.fail("measures", "'" + m + "' is not one of: crown, drop, sheet");
    if (m == "crown" && !s.film.present)
      t.fail("measures", "\"crown\" measures a crown rising from a [film]; this scene has none");
    (m == "crown" ? o.crown : m == "drop" ? o.drop : o.sheet) = true;
  }
}

// [[probe]]: pressure sensors on segments inside the domain, each with a unique column name.
void read_probes(TableReader& root, TableReader& out_t, Scene& s) {
  const auto& d = s.domain;
  const double xlo = d.symmetry_plane ? 0.0 : d.x_min;
  for (TableReader* t : root.array_of_tables("probe")) {
    ProbeSpec p;
    if (!t->has("name")) t->fail("name", "missing required key (the probes.csv column)");
    p.name = t->string("name", "");
    const bool plain = !p.name.empty() && std::all_of(p.name.begin(), p.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!plain) t->fail("name", "use letters, digits and '_' only");
    for (const auto& q : s.probes)
      if (q.name == p.name) t->fail("name", "\"" + p.name + "\" names two probes");
    if (t->has("at") == t->has("from")) t->fail("at", "give either at = [x, y] or from and to");
    if (t->has("from") != t->has("to"))
      t->fail(t->has("from") ? "to" : "from", "give both from and to");
    const std::string key = t->has("at") ? "at" : "from";
    p.from = t->pair(key, {0, 0});
    p.to = t->has("to") ? t->pair("to", {0, 0}) : p.from;
    for (const auto& [pt, k] :
         {std::pair{p.from, key}, std::pair{p.to, std::string(t->has("to") ? "to" : key)}})
      if (!(pt[0] >= xlo && pt[0] <= d.x_max && pt[1] >= d.y_min && pt[1] <= d.y_max))
        t->fail(k, "the point (" + fmt(pt[0]) + ", " + fmt(pt[1]) + ") m is outside the domain");
    p.line = t->line_of("name");
    s.probes.push_back(p);
  }
  if (s.probes.empty() && out_t.has("probe_interval"))
    out_t.fail("probe_interval", "the scene has no [[probe]] to sample");
}

void read_limits(TableReader& t, Scene& s) {
  s.limits.max_density_deviation =
      t.number("max_density_deviation", s.limits.max_density_deviation);
  positive(t, "max_density_deviation", s.limits.max_density_deviation);
  const double mp = t.number("max_particles", static_cast<double>(s.limits.max_particles));
  positive(t, "max_particles", mp);
  if (mp > 1e12) t.fail("max_particles", "must be at most 1e12");
  s.limits.max_particles = static_cast<long>(mp);
  s.limits.max_memory_gb = t.number("max_memory_gb", s.limits.max_memory_gb);
  positive(t, "max_memory_gb", s.limits.max_memory_gb);
  const double ms = t.number("max_steps", static_cast<double>(s.limits.max_steps));
  positive(t, "max_steps", ms);
  if (ms > 1e15) t.fail("max_steps", "must be at most 1e15");
  s.limits.max_steps = static_cast<long>(ms);
}

// A fixed step that could never reach the end time (dt = 1e-300) is refused before the run.
void check_fixed_step(Scene& s, TableReader& integ_t) {
  const double dt = s.integrator.dt;
  if (!(dt > 0) || s.integrator.method == "cvode-adams") return;
  const double steps = s.output.end_time / dt;
  if (!(steps <= static_cast<double>(s.limits.max_steps)))
    integ_t.fail(
        "dt", "a fixed step of " + fmt(dt) + " s needs ~" + fmt(steps) +
                  " steps to reach output.end_time = " + fmt(s.output.end_time) +
                  " s, above limits.max_steps = " + fmt(static_cast<double>(s.limits.max_steps)));
}

// A key that the scene's choices leave unused is refused (docs/scene-format.md lists which
// keys each method and term reads): it would otherwise be silently ignored. One exception:
// where the choice that leaves it unused was made on the command line (--set
// integrator.method=cvode-adams on a scene file that gives a pc key), the file's key is only
// warned about, so that a scene file can be run with another method or with a term off.
struct Unused {
  Scene& s;
  void operator()(TableReader& t, const std::string& key, bool used, TableReader& choice_t,
                  const std::string& choice_key, const std::string& because) const {
    if (used || !t.has(key)) return;
    if (choice_t.from_override(choice_key) && !t.from_override(key)) {
      s.warnings.push_back(t.dotted(key) + " (line " + std::to_string(t.line_of(key)) +
                           ") is not used by " + because + ": ignored");
      return;
    }
    t.fail(key, "not used by " + because);
  }
};

std::string quoted(const std::string& key, const std::string& v) {
  return key + " = \"" + v + "\"";
}

// Which integrator keys each method reads: pc, adaptive ERK, fixed-step ERK, CVODE. The step
// bound's keys (cfl, *_coeff) serve pc and adaptive ERK with integrator.stability_limit.
void check_unused_integrator_keys(Scene& s, TableReader& t) {
  struct Use {
    const char* key;
    bool pc, erk, erk_fixed, cvode;
  };
  static constexpr Use kUse[] = {
      {"table", false, true, true, false},         {"mls_mode", false, true, true, false},
      {"controller", false, true, false, false},   {"stability_limit", false, true, false, false},
      {"rtol", false, true, false, true},          {"atol_scale", false, true, false, true},
      {"max_order", false, false, false, true},    {"dt", true, true, true, false},
      {"cfl", true, true, false, false},           {"force_coeff", true, true, false, false},
      {"viscous_coeff", true, true, false, false}, {"capillary_coeff", true, true, false, false}};
  const auto& i = s.integrator;
  const Unused unused{s};
  const bool erk = i.method == "arkode-erk", fixed = erk && i.dt > 0;
  for (const Use& u : kUse) {
    const bool bound_key = std::string(u.key) == "cfl" || std::string(u.key).ends_with("_coeff");
    const bool by_method = i.method == "pc" ? u.pc : erk ? u.erk : u.cvode;
    if (!by_method) {
      unused(t, u.key, false, t, "method", quoted("integrator.method", i.method));
    } else if (fixed && !u.erk_fixed) {
      unused(t, u.key, false, t, "dt", "integrator.dt > 0 (a fixed step)");
    } else if (erk && bound_key && !i.stability_limit) {
      unused(t, u.key, false, t, "stability_limit", "integrator.stability_limit = false");
    }
  }
  if (erk && s.physics.mls_interval > 0)  // no hook edits the state: no mode to choose
    unused(t, "mls_mode", false, t, "method",
           "physics.mls_interval (MLS at fixed times restarts every method)");
}

// After the whole scene is read: which terms are on, and the keys of those that are off.
void check_unused_physics_keys(Scene& s, TableReader& t) {
  const auto& p = s.physics;
  const Unused unused{s};
  for (TermChoice& c : s.terms) {
    const auto [key, because] = c.type->off(s, *c.settings);
    c.on = key.empty();
    for (const std::string& k : c.type->keys) unused(t, k, c.on, t, key, because);
    if (c.on && c.type->warnings)
      for (std::string& w : c.type->warnings(s, *c.settings)) s.warnings.push_back(std::move(w));
  }
  unused(t, "mls_every", p.mls, t, "mls", "physics.mls = false");
  unused(t, "mls_interval", p.mls, t, "mls", "physics.mls = false");
  const auto& d = s.domain;
  const bool walls = d.wall_bottom || d.wall_left || d.wall_right || d.wall_top;
  for (const char* key : {"wall_tension", "wall_tension_cover", "wall_model"})
    unused(t, key, walls, t, key, "a domain without walls");
  unused(t, "wall_tension_cover", p.wall_tension, t, "wall_tension",
         "physics.wall_tension = false");
}

// Film top row y (lattice row y_min + n d0 with n = round(H/d0)).
double film_top(const Scene& s) {
  return s.domain.y_min + std::round(s.film.thickness / s.d0) * s.d0;
}

// Paper groups -> dimensional values; placement; reference speed; sound speed.
void derive(Scene& s, const Paper& paper, TableReader& fluid_t) {
  auto& f = s.fluid;
  const double D = s.drop.diameter;
  if (paper.We > 0) {
    if (!(f.sigma > 0)) fluid_t.fail("sigma", "paper.We needs a positive fluid.sigma");
    const double U = std::sqrt(paper.We * f.sigma / (f.rho0 * D));
    s.drop.velocity = {0.0, -U};
    s.notes.push_back("U = sqrt(We sigma/(rho0 D)) = " + fmt(U) + " m/s");
  }
  if (paper.H_star > 0) {
    s.film.thickness = paper.H_star * D;
    s.notes.push_back("H = H* D = " + fmt(s.film.thickness) + " m");
  }
  if (paper.Oh > 0) {
    f.mu = paper.Oh * std::sqrt(f.sigma * f.rho0 * D);
    s.notes.push_back("mu = Oh sqrt(sigma rho0 D) = " + fmt(f.mu) + " Pa s");
  }
  if (s.drop.present && !s.drop.center_y_given) {
    const double surface = s.film.present ? film_top(s) : s.domain.y_min;
    s.drop.center[1] = surface + s.d0 + 0.5 * D;
  }
  // Reference speed: impact speed, or the largest initial, free-fall or wall speed.
  double U = std::hypot(s.drop.velocity[0], s.drop.velocity[1]);
  const auto& g = s.drop.velocity_gradient;
  {  // largest speed of the linear field on the drop: R times the spectral norm of grad u
    const double fro2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2] + g[3] * g[3];
    const double det = g[0] * g[3] - g[1] * g[2];
    const double s2 = 0.5 * (fro2 + std::sqrt(std::max(0.0, fro2 * fro2 - 4 * det * det)));
    U = std::max(U, 0.5 * D * std::sqrt(s2));
  }
  double height = s.film.present ? s.film.thickness : 0.0;
  for (const auto& b : s.blocks) {
    height = std::max(height, b.size[1]);
    U = std::max({U, std::hypot(b.velocity[0], b.velocity[1]), b.taylor_green});
  }
  if (s.physics.gravity) U = std::max(U, std::sqrt(2.0 * std::abs(f.gravity) * height));
  const auto& dm = s.domain;  // a sliding wall drives the flow (the lid of a cavity)
  for (const auto& w : {dm.bottom_velocity, dm.top_velocity, dm.left_velocity, dm.right_velocity})
    U = std::max(U, std::hypot(w[0], w[1]));
  s.derived.U = U;
  s.derived.h = s.h_over_d0 * s.d0;
  if (s.drop.present && f.sigma > 0) {
    s.derived.We = f.rho0 * U * U * D / f.sigma;
    s.derived.Oh = f.mu / std::sqrt(f.sigma * f.rho0 * D);
    s.derived.H_star = s.film.present ? s.film.thickness / D : 0.0;
  }
  if (fluid_t.has("c") && fluid_t.has("c_over_U"))
    fluid_t.fail("c_over_U", "give either fluid.c or fluid.c_over_U, not both");
  if (fluid_t.has("c")) {
    f.c = fluid_t.number("c");
    positive(fluid_t, "c", f.c);
  } else {
    const double k = fluid_t.number("c_over_U", 10.0);
    positive(fluid_t, "c_over_U", k);
    if (!(U > 0)) fluid_t.fail("c", "no reference speed to scale: give fluid.c in m/s");
    f.c = k * U;
    s.notes.push_back("c = " + fmt(k) + " U = " + fmt(f.c) + " m/s");
  }
  if (U > 0 && f.c < 10.0 * U)
    s.warnings.push_back("fluid.c = " + fmt(f.c) + " m/s is under 10x the reference speed " +
                         fmt(U) + " m/s: density errors ~ Mach^2 may exceed 1%");
}

void check_geometry(Scene& s, TableReader& drop_t, TableReader& film_t, TableReader& root) {
  const auto& d = s.domain;
  const double eps = 1e-9 * s.d0;
  if (s.film.present) {
    if (!d.wall_bottom) film_t.fail("thickness", "a film needs a bottom wall (domain.walls)");
    if (s.film.thickness < s.d0 - eps)
      film_t.fail("thickness", "film " + fmt(s.film.thickness) +
                                   " m is thinner than one particle spacing d0 = " + fmt(s.d0) +
                                   " m");
    const double rows = std::round(s.film.thickness / s.d0);
    if (rows < 4)
      s.warnings.push_back("film has only " + fmt(rows) + " particle rows (fewer than 4)");
  }
  if (s.drop.present) {
    const double R = 0.5 * s.drop.diameter, cx = s.drop.center[0], cy = s.drop.center[1];
    if (s.film.present && cy - R < film_top(s) + 0.5 * s.d0 - eps)
      drop_t.fail(drop_t.has("center") ? "center" : "diameter", "the drop overlaps the film");
    const double xlo = s.domain.symmetry_plane ? -d.x_max : d.x_min;
    const bool wall_hit = (d.wall_bottom && cy - R < d.y_min + 0.5 * s.d0) ||
                          (d.wall_top && cy + R > d.y_max - 0.5 * s.d0) ||
                          (d.wall_left && cx - R < d.x_min + 0.5 * s.d0) ||
                          (d.wall_right && cx + R > d.x_max - 0.5 * s.d0);
    if (wall_hit)
      drop_t.fail(drop_t.has("center") ? "center" : "diameter", "the drop overlaps a wall");
    if (cx - R < xlo || cx + R > d.x_max || cy - R < d.y_min || cy + R > d.y_max)
      drop_t.fail(drop_t.has("center") ? "center" : "diameter",
                  "the drop does not fit inside the domain");
    if (s.domain.symmetry_plane && cx != 0.0 && cx - R < 0.0)
      drop_t.fail("center", "with a symmetry plane the drop must sit on x = 0 or wholly in x > 0");
  }
  for (const auto& b : s.blocks) {
    const bool inside = b.corner[0] >= d.x_min - eps && b.corner[0] + b.size[0] <= d.x_max + eps &&
                        b.corner[1] >= d.y_min - eps && b.corner[1] + b.size[1] <= d.y_max + eps;
    if (d.axisymmetric && b.corner[0] < -eps)
      throw InputError(s.file, b.line, "block", "an axisymmetric scene has no particles at r < 0");
    if (!inside) throw InputError(s.file, b.line, "block", "block does not fit inside the domain");
  }
  // Size before anything is generated: the lattice loops and the cell list scale with these.
  const double d0 = s.d0, width = d.x_max - d.x_min, height = d.y_max - d.y_min;
  double estimate = 0;
  if (s.film.present) estimate += width * s.film.thickness / (d0 * d0);
  if (s.drop.present) estimate += 0.785 * s.drop.diameter * s.drop.diameter / (d0 * d0);
  for (const auto& b : s.blocks) estimate += b.size[0] * b.size[1] / (d0 * d0);
  estimate += 2 * (width + height) * (2 * s.h_over_d0 + 1) / d0;  // walls
  if (!(estimate <= static_cast<double>(s.limits.max_particles)))
    root.fail("resolution", "the scene would make ~" + fmt(estimate) +
                                " particles, above limits.max_particles = " +
                                std::to_string(s.limits.max_particles));
  const double cells = (width + 8 * d0 * s.h_over_d0) * (height + 8 * d0 * s.h_over_d0) /
                       (4 * s.h_over_d0 * s.h_over_d0 * d0 * d0);
  if (!(cells <= 2e8))
    root.fail("domain", "the domain spans ~" + fmt(cells) +
                            " neighbour-search cells at this d0 (at most 2e8)");
  if (!s.drop.present && !s.film.present && s.blocks.empty())
    root.fail("drop", "the scene has no liquid: give a [drop], a [film] or a [[block]]");
}

// Records where every key and table stands, for errors raised after the reading.
void record_places(const toml::value& v, const std::string& prefix, const std::string& file,
                   std::map<std::string, Place>& out) {
  const auto loc = v.location();
  if (!prefix.empty() && loc.line() > 0) {
    const std::string f = loc.file_name();
    out[prefix] = {f.empty() || f == "unknown file" ? file : f, static_cast<int>(loc.line())};
  }
  if (v.is_table()) {
    for (const auto& [k, e] : v.as_table())
      record_places(e, prefix.empty() ? k : prefix + "." + k, file, out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.as_array().size(); ++i)
      if (v.as_array()[i].is_table())
        record_places(v.as_array()[i], prefix + "[" + std::to_string(i) + "]", file, out);
  }
}

Scene build(const toml::value& root_value, const std::string& file, const std::string& source) {
  Scene s;
  s.file = file;
  record_places(root_value, "", file, s.places);
  s.name = std::filesystem::path(file).stem().string();
  s.source = source;
  TableReader root(root_value, "", file);
  root.string("title", "");
  TableReader& paper_t = root.table("paper");
  const Paper paper = read_paper(paper_t);
  TableReader& fluid_t = root.table("fluid");
  TableReader& drop_t = root.table("drop");
  TableReader& film_t = root.table("film");
  TableReader& res_t = root.table("resolution");
  if (!res_t.present()) root.fail("resolution", "missing required table [resolution]");
  TableReader& dom_t = root.table("domain");
  if (!dom_t.present()) root.fail("domain", "missing required table [domain]");
  TableReader& out_t = root.table("output");
  if (!out_t.present()) root.fail("output", "missing required table [output]");

  read_resolution(res_t, s);
  read_fluid(fluid_t, s, paper, paper_t);
  read_drop(drop_t, s, paper, paper_t);
  read_film(film_t, s, paper, paper_t);
  read_blocks(root, s);
  read_domain(dom_t, s);
  TableReader& phys_t = root.table("physics");
  TableReader& integ_t = root.table("integrator");
  read_physics(phys_t, s);
  read_integrator(integ_t, s);
  read_output(out_t, s);
  read_probes(root, out_t, s);
  read_limits(root.table("limits"), s);
  check_fixed_step(s, integ_t);
  check_periodic(s, dom_t);
  derive(s, paper, fluid_t);
  check_geometry(s, drop_t, film_t, root);
  root.reject_unknown();
  root.keys_asked(s.keys_read);
  std::sort(s.keys_read.begin(), s.keys_read.end());
  s.keys_read.erase(std::unique(s.keys_read.begin(), s.keys_read.end()), s.keys_read.end());
  check_unused_integrator_keys(s, integ_t);
  check_unused_physics_keys(s, phys_t);
  return s;
}

// TOML files are UTF-8. toml11 3.7.1 reads past the end of its buffer on some invalid UTF-8
// (found by fuzz/scene_fuzz.cpp), so the bytes are checked before it sees them.
void check_utf8(const std::string& text, const std::string& file) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    const int len = c < 0x80           ? 1
                    : (c >> 5) == 0x6  ? 2
                    : (c >> 4) == 0xE  ? 3
                    : (c >> 3) == 0x1E ? 4
                                       : 0;
    bool ok = len > 0 && i + len <= text.size();
    for (int k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (ok && len == 2) ok = c >= 0xC2;  // no overlong encodings
    if (ok && len == 3) {
      const auto c1 = static_cast<unsigned char>(text[i + 1]);
      ok = !(c == 0xE0 && c1 < 0xA0) && !(c == 0xED && c1 >= 0xA0);  // overlong, surrogates
    }
    if (ok && len == 4) {
      const auto c1 = static_cast<unsigned char>(text[i + 1]);
      ok = c <= 0xF4 && !(c == 0xF0 && c1 < 0x90) && !(c == 0xF4 && c1 >= 0x90);
    }
    if (!ok) throw InputError(file, line, "(syntax)", "the file is not valid UTF-8");
    i += static_cast<std::size_t>(len);
  }
}

// toml11's parser recurses once per nested array or inline table: bound the depth before it
// sees the text (the fuzzer overflowed the stack with "[[[[..."). Strings and comments are
// skipped; a scene never needs more than a few levels.
void check_nesting(const std::string& text, const std::string& file) {
  constexpr int kMaxDepth = 32;
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const bool triple = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = triple ? std::string(3, c) : std::string(1, c);
      i += close.size();
      for (; i < text.size() && text.compare(i, close.size(), close) != 0; ++i) {
        if (text[i] == '\n') {
          ++line;
          if (!triple) break;  // an unterminated string: toml11 reports it
        }
        if (c == '"' && text[i] == '\\') ++i;  // escaped character
      }
      if (i < text.size() && text[i] != '\n')
        i += close.size() - 1;
      else if (i < text.size())
        ++line;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth)
        throw InputError(file, line, "(syntax)", "arrays or tables nested more than 32 deep");
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}

Scene load_from_stream(std::istream& in, const std::string& file,
                       const std::vector<std::string>& overrides) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  check_utf8(text, file);
  check_nesting(text, file);
  toml::value root;
  try {
    std::istringstream checked(text);
    root = toml::parse(checked, file);
  } catch (const toml::exception& e) {
    // toml11's message spans several lines; the first names the problem.
    std::string msg = e.what();
    const auto nl = msg.find('\n');
    msg = msg.substr(0, nl);
    if (msg.rfind("[error] ", 0) == 0) msg = msg.substr(8);
    throw InputError(file, static_cast<int>(e.location().line()), "(syntax)", msg);
  }
  try {
    for (std::size_t k = 0; k < overrides.size(); ++k)
      scene_detail::apply_override(root, overrides[k], static_cast<int>(k + 1));
    return build(root, file, toml::format(root));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // anything else a strange file provokes: still one line
    std::string msg = e.what();
    msg = msg.substr(0, msg.find('\n'));
    throw InputError(file, 1, "(scene)", msg);
  }
}

void flatten(const toml::value& v, const std::string& prefix,
             std::map<std::string, std::string>& out) {
  if (v.is_table()) {
    for (const auto& [k, e] : v.as_table()) flatten(e, prefix.empty() ? k : prefix + "." + k, out);
  } else {
    out[prefix] = toml::format(v);
  }
}

}  // namespace

// KeyReader (term_keys.hpp): the [physics] table's reader as the terms see it.
bool KeyReader::has(const std::string& key) const {
  return t_.has(key);
}
bool KeyReader::boolean(const std::string& key, bool fallback) {
  return t_.boolean(key, fallback);
}
double KeyReader::number(const std::string& key, double fallback) {
  return t_.number(key, fallback);
}
int KeyReader::integer(const std::string& key, int fallback) {
  return t_.integer(key, fallback);
}
std::string KeyReader::choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& allowed) {
  const std::string v = t_.string(key, fallback);
  one_of(t_, key, v, allowed);
  return v;
}
double KeyReader::positive(const std::string& key, double fallback) {
  const double v = t_.number(key, fallback);
  crownsph::positive(t_, key, v);
  return v;
}
double KeyReader::non_negative(const std::string& key, double fallback) {
  const double v = t_.number(key, fallback);
  crownsph::non_negative(t_, key, v);
  return v;
}
double KeyReader::in_range(const std::string& key, double fallback, double lo, double hi) {
  const double v = t_.number(key, fallback);
  if (!(v >= lo && v <= hi))
    t_.fail(key, "must lie in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
  return v;
}
void KeyReader::fail(const std::string& key, const std::string& what) const {
  t_.fail(key, what);
}
void KeyReader::unused(const std::string& key, bool used, const std::string& choice_key,
                       const std::string& because) {
  Unused{s_}(t_, key, used, t_, choice_key, because);
}

bool Scene::term_on(const std::string& name) const {
  for (const TermChoice& c : terms)
    if (c.on && std::string(c.type->name) == name) return true;
  return false;
}

Place Scene::place_of(const std::string& key) const {
  for (std::string k = key;;) {
    if (auto it = places.find(k); it != places.end()) return it->second;
    const auto dot = k.rfind('.');
    if (dot == std::string::npos) return {file, 1};
    k.resize(dot);
  }
}

void Scene::fail(const std::string& key, const std::string& what) const {
  const Place p = place_of(key);
  throw InputError(p.file, p.line, key, what);
}

std::vector<std::string> scene_differences(const std::string& a, const std::string& b) {
  std::istringstream ia(a), ib(b);
  std::map<std::string, std::string> fa, fb;
  flatten(toml::parse(ia, "a"), "", fa);
  flatten(toml::parse(ib, "b"), "", fb);
  std::vector<std::string> keys;
  for (const auto& [k, v] : fa)
    if (!fb.count(k) || fb[k] != v) keys.push_back(k);
  for (const auto& [k, v] : fb)
    if (!fa.count(k)) keys.push_back(k);
  return keys;
}

std::string canonical_scene(const std::string& text) {
  std::istringstream in(text);
  std::map<std::string, std::string> leaves;
  flatten(toml::parse(in, "scene"), "", leaves);
  std::string out;
  for (const auto& [k, v] : leaves) out += k + " = " + v + "\n";
  return out;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "(file)", "cannot open the scene file");
  return load_from_stream(in, path, overrides);
}

Scene load_scene_text(const std::string& text, const std::string& name,
                      const std::vector<std::string>& overrides) {
  std::istringstream in(text);
  return load_from_stream(in, name, overrides);
}

}  // namespace crownsph
