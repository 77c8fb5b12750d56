#pragma once
// A validated description of one run, in SI units (docs/scene-format.md lists every key).
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "crownsph/kernel/kernel.hpp"

namespace crownsph {

struct FluidProps {
  double rho0 = 1000.0;    // reference density [kg/m^3]
  double mu = 0.0;         // dynamic viscosity [Pa s]
  double sigma = 0.0;      // surface tension coefficient [N/m]
  double c = 0.0;          // speed of sound of the equation of state (1) [m/s]
  double gravity = -9.81;  // vertical gravitational acceleration (body force) [m/s^2]
  double gravity_x = 0.0;  // horizontal body force per unit mass [m/s^2] (a pressure gradient)
};

struct DropSpec {
  bool present = false;
  double diameter = 0.0;               // [m]
  std::array<double, 2> center{0, 0};  // [m]; y is derived (one d0 above the film) unless given
  bool center_y_given = false;
  std::array<double, 2> velocity{0, 0};                 // uniform velocity [m/s]
  std::array<double, 4> velocity_gradient{0, 0, 0, 0};  // du/dx, du/dy, dv/dx, dv/dy [1/s]
  double center_pressure = 0.0;  // initial p = p_c (1 - r^2/R^2), set through the density [Pa]
};

struct FilmSpec {
  bool present = false;
  double thickness = 0.0;  // H [m]
};

struct BlockSpec {
  std::array<double, 2> corner{0, 0};  // lower-left corner [m]
  std::array<double, 2> size{0, 0};    // width, height [m]
  std::array<double, 2> velocity{0, 0};
  bool hydrostatic = true;
  // > 0: a Taylor-Green vortex of this speed [m/s] and of the block's (square) size as its period:
  // u = U sin kx cos ky, v = -U cos kx sin ky, p = rho0 U^2 (cos 2kx + cos 2ky) / 4 (through
  // the density), k = 2 pi / size, instead of `velocity` and the hydrostatic density.
  double taylor_green = 0.0;
  int line = 0;  // scene-file line, for error messages
};

struct DomainSpec {
  double x_min = -1, x_max = 1, y_min = 0, y_max = 1;  // [m]
  bool wall_bottom = false, wall_left = false, wall_right = false, wall_top = false;
  bool symmetry_plane = false;  // mirror plane at x = 0 replacing the half x < 0
  // domain.geometry = "axisymmetric": x is the radius r >= 0 and y the axis; every particle is a
  // ring about the axis x = 0, which is mirrored as a symmetry plane is (docs/model.md).
  bool axisymmetric = false;
  bool periodic_x = false, periodic_y = false;  // a particle leaving one side enters the other
  // Tangential velocity of each wall [m/s] (R-particles carry it; the wall stays in place).
  std::array<double, 2> bottom_velocity{0, 0}, top_velocity{0, 0}, left_velocity{0, 0},
      right_velocity{0, 0};
};

// The model's own switches and the MLS re-initialisation. Each physical term (viscosity, Pi,
// XSPH, surface tension, delta-SPH) reads its keys of [physics] itself (term_keys.hpp, src/terms/).
struct PhysicsSpec {
  bool pressure = true, gravity = true, mls = true;
  int mls_every = 20;  // steps between MLS re-initialisations (10): the paper's recipe
  // > 0: MLS at the fixed times t_k = k mls_interval [s] instead, where every integrator stops
  // and restarts: the solution then depends on time and state only (docs/model.md).
  double mls_interval = 0.0;
  // Wall particles take the (possibly negative) pressure of section 3 (MODEL.md: yes). False
  // clamps it at zero, so that a wall never pulls fluid under tension into itself.
  bool wall_tension = true;
  // A wall particle carries tension only in proportion to how fully liquid covers its kernel
  // (docs/model.md, "Walls under tension"): none at or below this coverage, all at 1. 0 gives
  // MODEL.md's walls as written; 0.5 by default, so that no shipped scene needs a clamp.
  double wall_tension_cover = 0.5;
  // How wall particles take their pressure (docs/model.md, "Walls"): "paper", MODEL.md section 3
  // (the Shepard mean (11) at R-particles, extrapolated to I-particles); "adami", the generalised
  // wall of Adami, Hu & Adams 2012, each wall particle's Shepard mean of p_f + rho_f g . r_wf.
  std::string wall_model = "paper";
};

struct TermType;
struct TermSettings;
// A scene's choice for one registered term (term_keys.hpp): its settings, and whether it is on.
struct TermChoice {
  const TermType* type = nullptr;
  std::shared_ptr<const TermSettings> settings;
  bool on = false;
};

struct IntegratorSpec {
  std::string method = "pc";  // pc | arkode-erk | cvode-adams
  std::string table = "DORMAND_PRINCE_7_4_5";
  std::string controller = "PID";
  double rtol = 1e-4;
  double atol_scale = 1.0;  // absolute tolerances = atol_scale * rtol * (d0, U, rho0)
  double dt = 0.0;          // fixed step [s]; 0 = adaptive
  double cfl = 0.3;         // acoustic Courant number
  double force_coeff = 0.25, viscous_coeff = 0.125, capillary_coeff = 0.25;
  bool stability_limit = true;    // give ARKODE the explicit stability bound
  int max_order = 12;             // CVODE Adams
  std::string mls_mode = "hook";  // hook | reset (ARKODE only)
  bool step_log = false;
};

struct OutputSpec {
  double end_time = 0.0;      // [s]
  std::vector<double> times;  // output times [s], ascending, the last one is end_time
  double probe_interval = 0;  // [s] between rows of probes.csv (end_time / 1000 by default)
  // Per-frame measures in diagnostics.csv (output.measures): "crown" (needs a film; the default
  // with one), "drop", "sheet".
  bool crown = false, drop = false, sheet = false;
};

// A pressure sensor on the segment [from, to] (analysis/probes.hpp), one probes.csv column.
struct ProbeSpec {
  std::string name;
  std::array<double, 2> from{0, 0}, to{0, 0};  // [m]
  int line = 0;                                // scene-file line, for error messages
};

struct LimitsSpec {
  double max_density_deviation = 0.1;  // stop when max |rho/rho0 - 1| exceeds it
  long max_particles = 5'000'000;
  double max_memory_gb = 16.0;     // refuse a run whose memory estimate exceeds it [GB]
  long max_steps = 1'000'000'000;  // refuse a run estimated to need more steps; stop at it
};

struct Derived {   // printed at start and echoed in summary.json
  double U = 0.0;  // impact / reference speed [m/s]
  double We = 0.0, Oh = 0.0, H_star = 0.0;
  double h = 0.0;  // smoothing length [m]
};

// Where a key was given: its file (or "--set[k]" for the k-th override) and line.
struct Place {
  std::string file;
  int line = 0;
};

struct Scene {
  std::string file;    // where it came from
  std::string name;    // file stem
  std::string source;  // the merged TOML text (file plus overrides)
  FluidProps fluid;
  DropSpec drop;
  FilmSpec film;
  std::vector<BlockSpec> blocks;
  std::vector<ProbeSpec> probes;
  DomainSpec domain;
  double d0 = 0.0, h_over_d0 = 1.5;              // lattice spacing [m], h/d0
  KernelKind kernel = KernelKind::cubic_spline;  // resolution.kernel (MODEL.md's spline)
  PhysicsSpec physics;
  std::vector<TermChoice> terms;  // one per registered term, in registry order
  IntegratorSpec integrator;
  OutputSpec output;
  LimitsSpec limits;
  Derived derived;
  std::vector<std::string> warnings;    // legal but suspicious values, printed once
  std::vector<std::string> keys_read;   // every key the reader asked for (sorted, dotted)
  std::vector<std::string> notes;       // derived values worth printing
  std::map<std::string, Place> places;  // every dotted key and table given -> where

  // Whether the registered term `name` is on.
  bool term_on(const std::string& name) const;
  // The place of a dotted key: its own line, else its table's, else the file's first line.
  Place place_of(const std::string& key) const;
  // Throws InputError naming `key` at place_of(key).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
};

// Reads, overrides (each "a.b.c=value") and validates. Throws InputError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// The dotted keys whose values differ between two scene texts (TOML), e.g. for --resume.
std::vector<std::string> scene_differences(const std::string& a, const std::string& b);
// A scene text's canonical form: one `dotted.key = value` line per leaf, keys sorted, values as
// toml11 formats them. Comments, layout, key order and the spelling of numbers drop out, so two
// texts of the same scene give the same string (compare/sweep.py keys its cache on it).
std::string canonical_scene(const std::string& text);

Scene load_scene_text(const std::string& text, const std::string& name,
                      const std::vector<std::string>& overrides = {});

}  // namespace crownsph
