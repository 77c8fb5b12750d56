// crownsph: run / info / --help. Exit status: 0 done, 1 usage, 2 bad input, 3 unstable run,
// 4 system error (docs/running.md).
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "crownsph/analysis/state_diff.hpp"
#include "crownsph/error.hpp"
#include "crownsph/io/file.hpp"
#include "crownsph/parallel/communicator.hpp"
#include "crownsph/run/simulation.hpp"
#include "crownsph/version.hpp"
#include "progress.hpp"
#include "spectrum_command.hpp"

namespace fs = std::filesystem;
using namespace crownsph;

namespace {

const char* kUsage = R"(crownsph - SPH drop impact on a liquid film

usage:
  crownsph run SCENE.toml [--out DIR] [--set KEY=VALUE ...] [--overwrite] [--fixed-threads]
  crownsph run --resume DIR [SCENE.toml] [--set KEY=VALUE ...] [--force] [--fixed-threads]
  crownsph info SCENE.toml [--set KEY=VALUE ...] [--json | --canonical]
  crownsph diff RUN_A RUN_B [--time T] [--json]
  crownsph spectrum RUN_DIR [--time T] [--set KEY=VALUE ...] [--nev N] [--out FILE]
                    [--horizon T_H [--growth G]] [--dense]
  crownsph --help | --version

run    advances the scene and writes DIR/particles.h5, particles.xdmf, diagnostics.csv,
       summary.json (DIR defaults to runs/<scene name>)
info   prints particle counts, derived parameters, the step size and a cost estimate
       (--json: the same as one JSON object, SI units, for scripts; --canonical: the scene
       with its overrides as sorted `key = value` lines, what compare/ keys its cache on)
diff   RMS and maximum differences of the fluid state between two runs of the same particles
       at time T [s] (default: the last frames), positions / d0, velocities / U, densities / rho0
       (--json: the same as one JSON object)
spectrum  the N (24) eigenvalues of largest magnitude of the Jacobian df/dy at a frame (time T
       [s], default the last), by Arnoldi, and the largest stable Courant number dt c/h that pc's
       and every ERK table's stability function predicts for them; writes
       RUN_DIR/spectrum_tT.json (--set: switch terms off, e.g. --set physics.viscosity=false);
       --horizon: also the largest C at which no mode grows by more than G (1e4) in T_H [s];
       --dense: every eigenvalue, from the dense Jacobian (a few thousand unknowns at most),
       and the modes that grow: each one's rate, the particles it spreads over and its share in
       the surface layer (docs/integrators.md, "Growing modes")
--resume  continues DIR's run from its last complete frame (bit-identical for pc); a scene
       given with it must match the run's (--force to override)
Ctrl-C / TERM  finishes the step, writes a frame, exits 130 / 143; a second one exits at once
--set  overrides any scene key, e.g. --set integrator.cfl=0.2 --set resolution.d0=1e-4

Threads: at most OMP_NUM_THREADS (default: all cores), fewer while other processes keep
cores busy (a note says so); --fixed-threads keeps exactly OMP_NUM_THREADS.
Exit status: 0 finished, 1 usage,
2 bad scene input, 3 the run went unstable, 4 a system error (file, HDF5),
130 / 143 interrupted by Ctrl-C / TERM.
)";

struct Args {
  std::string command, scene, out, resume;
  std::vector<std::string> sets;
  bool overwrite = false, force = false, fixed_threads = false, json = false, canonical = false;
};

Args parse_args(int argc, char** argv) {
  Args a;
  if (argc < 2) throw std::invalid_argument("missing command");
  a.command = argv[1];
  for (int k = 2; k < argc; ++k) {
    const std::string s = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw std::invalid_argument(s + " needs a value");
      return argv[++k];
    };
    if (s == "--out")
      a.out = value();
    else if (s == "--set")
      a.sets.push_back(value());
    else if (s.rfind("--set=", 0) == 0)
      a.sets.push_back(s.substr(6));
    else if (s == "--overwrite")
      a.overwrite = true;
    else if (s == "--resume")
      a.resume = value();
    else if (s == "--force")
      a.force = true;
    else if (s == "--fixed-threads")
      a.fixed_threads = true;
    else if (s == "--json")
      a.json = true;
    else if (s == "--canonical")
      a.canonical = true;
    else if (!s.empty() && s[0] == '-')
      throw std::invalid_argument("unknown option " + s);
    else if (a.scene.empty())
      a.scene = s;
    else
      throw std::invalid_argument("unexpected argument " + s);
  }
  if (a.scene.empty() && a.resume.empty())
    throw std::invalid_argument(a.command + " needs a scene file");
  if (a.json && a.canonical)
    throw std::invalid_argument("info takes --json or --canonical, not both");
  if (!a.resume.empty() && (!a.out.empty() || a.overwrite))
    throw std::invalid_argument(
        "--resume DIR continues in DIR: it takes neither --out nor --overwrite");
  return a;
}

void print_scene(const Scene& s, const Layout& L) {
  std::size_t nr = 0;
  for (auto k : L.walls.kind) nr += (k == Kind::WallR);
  std::printf("scene      %s\n", s.file.c_str());
  for (const auto& n : s.notes) std::printf("derived    %s\n", n.c_str());
  std::printf("particles  %zu fluid, %zu wall R, %zu wall I%s\n", L.fluid.size(), nr,
              L.walls.size() - nr,
              L.axisymmetric     ? " (rings about the axis x = 0)"
              : L.symmetry_plane ? " (half domain, symmetry plane at x = 0)"
                                 : "");
  std::printf("geometry   %s\n",
              L.axisymmetric ? "axisymmetric: x is the radius r, y the axis" : "planar");
  std::printf("lattice    d0 = %.4g m, h = %.4g m (h/d0 = %.3g), %s kernel\n", s.d0, L.h,
              s.h_over_d0, kernel_name(s.kernel).c_str());
  std::printf("fluid      rho0 = %.6g kg/m^3, mu = %.4g Pa s, sigma = %.4g N/m, c = %.4g m/s\n",
              s.fluid.rho0, s.fluid.mu, s.fluid.sigma, s.fluid.c);
  if (s.drop.present)
    std::printf("drop       D = %.4g m, U = %.4g m/s, centre (%.4g, %.4g) m\n", s.drop.diameter,
                std::hypot(s.drop.velocity[0], s.drop.velocity[1]), s.drop.center[0],
                s.drop.center[1]);
  if (s.film.present)
    std::printf("film       H = %.4g m (%ld rows)\n", s.film.thickness,
                std::lround(s.film.thickness / s.d0));
  if (s.derived.We > 0)
    std::printf("groups     We = %.4g, Oh = %.4g, H* = %.4g\n", s.derived.We, s.derived.Oh,
                s.derived.H_star);
  std::printf("reference  U = %.4g m/s, c/U = %.3g\n", s.derived.U,
              s.derived.U > 0 ? s.fluid.c / s.derived.U : 0.0);
  std::string on, off;
  for (const TermChoice& c : s.terms) (c.on ? on : off) += std::string(", ") + c.type->name;
  std::printf("terms      %s%s%s\n", on.empty() ? "none" : on.c_str() + 2,
              off.empty() ? "" : "  (off: ", off.empty() ? "" : (off.substr(2) + ")").c_str());
  for (const ProbeSpec& p : s.probes)  // probes.csv's columns (docs/scene-format.md)
    std::printf("probe      %s: (%.6g, %.6g) to (%.6g, %.6g) m, every %.3g s\n", p.name.c_str(),
                p.from[0], p.from[1], p.to[0], p.to[1], s.output.probe_interval);
  for (const auto& w : s.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

// Disk for all frames: per particle and frame, 6 doubles, an id and a kind, plus HDF5 headers.
double estimate_disk_bytes(const Scene& s, const Layout& L) {
  const double particles = static_cast<double>(L.fluid.size() + L.walls.size());
  return static_cast<double>(s.output.times.size() + 1) * (particles * (6 * 8 + 8 + 1) + 20e3);
}

// A run whose frames would not fit on the output's file system is refused before it starts
// (exit 4): it would stop at a full disk hours later. --force runs it anyway.
void check_free_space(const Scene& s, const Layout& L, const std::string& out, const Args& a) {
  double need = estimate_disk_bytes(s, L);
  if (!a.resume.empty() && fs::exists(out + "/particles.h5")) {  // only the frames still to come
    const double total = static_cast<double>(s.output.times.size() + 1);
    need *= std::max(0.0, total - static_cast<double>(count_frames(out))) / total;
  }
  const double free = free_bytes(out);
  if (free < 0 || need <= free || a.force) return;
  char msg[300];
  std::snprintf(msg, sizeof msg,
                "the run needs ~%.1f MB for its frames, and the file system of %s has %.1f MB "
                "free (pass --force to start anyway)",
                need / 1e6, out.c_str(), free / 1e6);
  throw SystemError(msg);
}

// A number for JSON: every digit a double holds, null where it is not finite.
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

int cmd_diff(int argc, char** argv) {
  std::vector<std::string> runs;
  double t = -1;
  bool json = false;
  for (int k = 2; k < argc; ++k) {
    const std::string s = argv[k];
    if (s == "--json") {
      json = true;
    } else if (s == "--time" && k + 1 < argc) {
      char* end = nullptr;
      t = std::strtod(argv[++k], &end);
      if (!end || *end != '\0' || !(t >= 0))
        throw std::invalid_argument("--time needs a time >= 0 in seconds");
    } else if (!s.empty() && s[0] == '-') {
      throw std::invalid_argument("unknown option " + s);
    } else {
      runs.push_back(s);
    }
  }
  if (runs.size() != 2) throw std::invalid_argument("diff needs two run folders");
  const Frame a = read_frame(runs[0], frame_near(runs[0], t));
  const Frame b = read_frame(runs[1], frame_near(runs[1], t < 0 ? a.time : t));
  const StateDiff d = diff_frames(
      a, b, run_attribute(runs[0], "d0 [m]"), run_attribute(runs[0], "U [m/s]"),
      run_attribute(runs[0], "rho0 [kg/m^3]"), run_attribute(runs[0], "period_x [m]", 0),
      run_attribute(runs[0], "period_y [m]", 0));
  if (json) {  // the same numbers for scripts (compare/integrator_study.py), keys with units
    auto field = [](const char* name, const FieldDiff& f) {
      return std::string("\"") + name + "\": {\"rms\": " + json_number(f.rms) +
             ", \"max\": " + json_number(f.max) + "}, ";
    };
    std::printf("%s\n",
                ("{\"time_a [s]\": " + json_number(d.time_a) + ", \"time_b [s]\": " +
                 json_number(d.time_b) + ", \"fluid\": " + std::to_string(d.fluid) + ", " +
                 field("position [d0]", d.position) + field("velocity [U]", d.velocity) +
                 field("density [rho0]", d.density) + "\"peak_pressure [Pa]\": [" +
                 json_number(d.peak_pressure_a) + ", " + json_number(d.peak_pressure_b) + "]}")
                    .c_str());
    return 0;
  }
  std::printf("frames     t = %.9g s and %.9g s, %zu fluid particles\n", d.time_a, d.time_b,
              d.fluid);
  std::printf("%-10s %14s %14s\n", "field", "RMS", "max");
  std::printf("%-10s %14.6e %14.6e   [d0]\n", "position", d.position.rms, d.position.max);
  std::printf("%-10s %14.6e %14.6e   [U]\n", "velocity", d.velocity.rms, d.velocity.max);
  std::printf("%-10s %14.6e %14.6e   [rho0]\n", "density", d.density.rms, d.density.max);
  std::printf("peak p     %.6g Pa and %.6g Pa\n", d.peak_pressure_a, d.peak_pressure_b);
  return 0;
}

// `crownsph info --json`: what info prints, as one object; the keys carry their units. A bound
// that does not apply (no viscosity: no viscous bound) is null.
void print_info_json(const Scene& s, const Layout& L, const RightHandSide::Bounds& b, double dt,
                     double steps, double eval_s, double mem, double disk, double pairs) {
  const auto num = json_number;
  std::size_t nr = 0;
  for (auto k : L.walls.kind) nr += (k == Kind::WallR);
  std::string file;
  for (char c : s.file) file += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  std::string j = "{\"scene\": \"" + file +
                  "\", \"particles\": {\"fluid\": " + std::to_string(L.fluid.size()) +
                  ", \"wall_R\": " + std::to_string(nr) +
                  ", \"wall_I\": " + std::to_string(L.walls.size() - nr) + "}";
  const std::pair<const char*, double> fields[] = {
      {"d0 [m]", L.d0},
      {"h [m]", L.h},
      {"U [m/s]", s.derived.U},
      {"c [m/s]", s.fluid.c},
      {"rho0 [kg/m^3]", s.fluid.rho0},
      {"mu [Pa s]", s.fluid.mu},
      {"sigma [N/m]", s.fluid.sigma},
      {"We", s.derived.We},
      {"Oh", s.derived.Oh},
      {"H_star", s.derived.H_star},
      {"dt [s]", dt},
      {"steps", steps},
      {"seconds_per_evaluation [s]", eval_s},
      {"threads", omp_get_max_threads()},
      {"memory [B]", mem},
      {"disk [B]", disk},
      {"frames", static_cast<double>(s.output.times.size() + 1)},
      {"pairs_per_particle", pairs}};
  for (const auto& [k, v] : fields) j += ", \"" + std::string(k) + "\": " + num(v);
  j += ", \"symmetry_plane\": " + std::string(L.symmetry_plane ? "true" : "false");
  j += ", \"geometry\": \"" + std::string(L.axisymmetric ? "axisymmetric" : "planar") + "\"";
  j += ", \"terms\": [";  // the registered terms the scene turns on, in the order f applies them
  std::string sep;
  for (const TermChoice& c : s.terms)
    if (c.on) j += sep + "\"" + c.type->name + "\"", sep = ", ";
  j += "]";
  // Every registered term's bound name appears (null where the term is off or sets none).
  j += ", \"bounds [s]\": {\"acoustic\": " + num(b.acoustic) + ", \"force\": " + num(b.force);
  for (const TermType* t : term_types())
    if (*t->bound_name != '\0')
      j += ", \"" + std::string(t->bound_name) + "\": " + num(b.of(t->bound_name));
  j += "}}";
  std::puts(j.c_str());
}

int cmd_info(const Args& a) {
  const Scene s = load_scene(a.scene, a.sets);
  if (a.canonical) {  // validated above: a bad scene exits 2 like any other command
    std::fputs(canonical_scene(s.source).c_str(), stdout);
    return 0;
  }
  Simulation sim(s);
  if (!a.json) print_scene(s, sim.layout());
  const std::size_t nf = sim.layout().fluid.size();
  std::vector<double> y(5 * nf), yd(5 * nf);
  pack_initial_state(sim.layout().fluid, y.data());
  sim.rhs().evaluate(0.0, y.data(), yd.data());  // warm-up: threads, first touch of memory
  std::vector<double> times;
  for (int k = 0; k < 5; ++k) {
    const double t0 = omp_get_wtime();
    sim.rhs().evaluate(0.0, y.data(), yd.data());
    times.push_back(omp_get_wtime() - t0);
  }
  std::sort(times.begin(), times.end());
  const double eval = times[2];  // median of 5
  const auto& ig = s.integrator;
  const auto b = sim.rhs().bounds(ig);
  const double dt = ig.dt > 0 ? ig.dt : b.min();
  const double steps = std::ceil(s.output.end_time / dt);
  if (a.json) {
    print_info_json(s, sim.layout(), b, dt, steps, eval, estimate_memory_bytes(s, sim.layout()),
                    estimate_disk_bytes(s, sim.layout()),
                    static_cast<double>(sim.rhs().pairs()) /
                        static_cast<double>(nf + sim.layout().walls.size()));
    return 0;
  }
  std::string terms;
  for (const auto& [name, bound] : b.terms) {
    char buf[48];
    std::snprintf(buf, sizeof buf, ", %s %.3g", name.c_str(), bound);
    terms += buf;
  }
  std::printf("step       dt = %.4g s  (bounds: acoustic %.3g, force %.3g%s s)\n", dt, b.acoustic,
              b.force, terms.c_str());
  std::printf(
      "estimate   %.0f steps to t = %.4g s, %.0f evaluations (pc), ~%.0f s at %.3g ms per "
      "evaluation"
      " on %d threads\n",
      steps, s.output.end_time, 2 * steps, 2 * steps * eval, 1e3 * eval, omp_get_max_threads());
  std::printf("memory     ~%.2f GB estimated; disk ~%.1f MB for %zu frames\n",
              estimate_memory_bytes(s, sim.layout()) / 1e9,
              estimate_disk_bytes(s, sim.layout()) / 1e6, s.output.times.size() + 1);
  std::printf(
      "neighbours %.1f per particle\n",
      static_cast<double>(sim.rhs().pairs()) / static_cast<double>(nf + sim.layout().walls.size()));
  return 0;
}

// First Ctrl-C or TERM: finish the step, write a frame, stop. Second: exit at once (every
// frame already on disk stays readable: each is renamed into place when complete).
std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int sig) {
  if (g_stop_signal.load() != 0) _exit(128 + sig);
  g_stop_signal.store(sig);
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// The scene of a run: from the file (new run), or the one stored in the output folder
// (resume), checked against a scene given on the command line.
Scene scene_for_run(const Args& a, const std::string& out) {
  if (a.resume.empty()) return load_scene(a.scene, a.sets);
  const std::string stored = out + "/scene.toml";
  if (!fs::exists(stored))
    throw InputError(out, 0, "--resume", "not a crownsph output folder (no scene.toml)");
  Scene old = load_scene(stored);
  if (a.scene.empty() && a.sets.empty()) return old;
  Scene now = a.scene.empty() ? load_scene(stored, a.sets) : load_scene(a.scene, a.sets);
  const auto diff = scene_differences(old.source, now.source);
  if (!diff.empty() && !a.force) {
    std::string keys;
    for (const auto& k : diff) keys += (keys.empty() ? "" : ", ") + k;
    throw InputError(
        a.scene.empty() ? stored : a.scene, 0, "--resume",
        "the scene differs from the run's in " + keys + " (pass --force to resume anyway)");
  }
  return now;
}

// "2 threads", or "1-2 threads (2: 1.2 s, 1: 3.4 s)" when the load changed the count.
std::string thread_use(const RunResult& r) {
  std::string used, most;
  int n_used = 0;
  for (std::size_t n = r.seconds_at_threads.size(); n-- > 1;) {
    if (r.seconds_at_threads[n] <= 0) continue;
    char b[64];
    std::snprintf(b, sizeof b, "%s%zu: %.1f s", n_used ? ", " : "", n, r.seconds_at_threads[n]);
    used += b;
    ++n_used;
  }
  most = std::to_string(r.max_threads) + (r.max_threads == 1 ? " thread" : " threads");
  return n_used > 1 ? "up to " + most + " (" + used + ")" : most;
}

bool finished_run(const std::string& out) {
  std::ifstream in(out + "/summary.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.find("\"status\": \"finished\"") != std::string::npos;
}

int cmd_run(const Args& a) {
  std::string out = !a.resume.empty() ? a.resume : a.out;
  if (!a.resume.empty() && finished_run(out)) {
    std::printf("crownsph: %s holds a finished run; nothing to resume\n", out.c_str());
    return 0;
  }
  const Scene s = scene_for_run(a, out);
  if (out.empty()) out = "runs/" + s.name;
  Simulation sim(s);           // builds the layout: input errors surface before anything is written
  check_integrator_choice(s);  // the integrator choice is input too
  sim.check_step_count();
  print_scene(s, sim.layout());
  const double mem = estimate_memory_bytes(s, sim.layout());
  std::printf("memory     ~%.2f GB estimated (limits.max_memory_gb = %.3g); disk ~%.1f MB\n",
              mem / 1e9, s.limits.max_memory_gb, estimate_disk_bytes(s, sim.layout()) / 1e6);
  if (mem > s.limits.max_memory_gb * 1e9)
    s.fail("limits.max_memory_gb",
           "the run needs ~" + std::to_string(mem / 1e9) + " GB, above the limit");
  if (a.resume.empty() && fs::exists(out / fs::path("summary.json")) && !a.overwrite)
    throw InputError(
        out, 0, "--out",
        "folder holds an earlier run; pass --overwrite to replace it or --resume to continue it");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw SystemError("cannot create the output folder " + out + ": " + ec.message());
  {
    const std::string probe = out + "/.crownsph_write_test";
    std::ofstream t(probe);
    if (!t) throw SystemError("cannot write into the output folder " + out);
    t.close();
    fs::remove(probe);
  }
  check_free_space(s, sim.layout(), out, a);
  std::printf("output     %s%s\n", out.c_str(), a.resume.empty() ? "" : " (resuming)");
  std::fflush(stdout);
  install_signal_handlers();
  cli::ProgressDisplay progress;
  RunOptions opt;
  opt.comm = Communicator::world();
  opt.out_dir = out;
  opt.resume = !a.resume.empty();
  opt.stop_signal = &g_stop_signal;
  if (opt.comm.root()) {
    opt.on_progress = [&](const Progress& p) { progress.update(p); };
    opt.on_note = [&](const std::string& msg) { progress.note(msg); };
  }
  opt.adaptive_threads = !a.fixed_threads;
  opt.comm.all(true);  // every process has checked the folder before the root writes into it
  const RunResult r = sim.run(opt);
  progress.finish();
  const auto& st = r.stats;
  std::printf("status     %s\n", r.status.c_str());
  if (!r.message.empty() && opt.comm.root())  // every process stopped alike: one says why
    std::fprintf(stderr, "%s: %s\n", r.status == "interrupted" ? "note" : "error",
                 r.message.c_str());
  if (r.resumed_from >= 0) std::printf("resumed    from t = %.6g s\n", r.resumed_from);
  std::printf("steps      %ld (%ld stability-limited), %ld rhs evaluations, %ld rejected\n",
              st.steps, st.stability_limited_steps, st.rhs_evals, st.error_test_failures);
  std::printf("dt         min %.4g, mean %.4g, max %.4g s\n", st.dt_min, st.dt_mean(), st.dt_max);
  std::printf("lists      rebuilt %ld times (neighbour candidates, docs/performance.md)\n",
              r.list_rebuilds);
  std::printf("wall time  %.2f s (%.2f s in the right-hand side, %.2f s elsewhere) on %s\n",
              r.wall_seconds, r.rhs_seconds, r.wall_seconds - r.rhs_seconds, thread_use(r).c_str());
  std::printf("results    %s/particles.h5, particles.xdmf, diagnostics.csv, summary.json\n",
              out.c_str());
  return r.exit_code;
}

// One line on stderr. Over several processes, bad input is met by every one alike and the
// first reports it; anything else names the process that met it.
void report_error(const std::exception& e, bool same_everywhere) {
  const Communicator world = Communicator::world();
  if (world.alone() || world.root())
    std::fprintf(stderr, "error: %s\n", e.what());
  else if (!same_everywhere)
    std::fprintf(stderr, "error (process %d): %s\n", world.rank(), e.what());
}

}  // namespace

int main(int argc, char** argv) {
  const MpiSession mpi(argc, argv);  // under mpirun: one process of a run split over several
  // The other processes compute the same checks and results as the first: it alone speaks,
  // except for an error only they meet.
  if (!Communicator::world().root()) std::freopen("/dev/null", "w", stdout);
  if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc >= 2 && std::strcmp(argv[1], "--version") == 0) {
    std::printf("crownsph %s (%s)%s\n", kVersion, kGitCommit,
                Communicator::mpi_built() ? ", with MPI" : "");
    return 0;
  }
  Args a;
  try {
    // The commands that read runs: bad input exits 2, a run folder that cannot be read 4, and a
    // usage error (std::invalid_argument) falls through to the usage below.
    using Tool = int (*)(int, char**);
    const Tool tool = argc < 2                                ? nullptr
                      : std::strcmp(argv[1], "diff") == 0     ? cmd_diff
                      : std::strcmp(argv[1], "spectrum") == 0 ? cmd_spectrum
                                                              : nullptr;
    if (tool) {
      try {
        return tool(argc, argv);
      } catch (const InputError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
      } catch (const std::invalid_argument&) {
        throw;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 4;
      }
    }
    a = parse_args(argc, argv);
    if (a.command != "run" && a.command != "info" && a.command != "diff")
      throw std::invalid_argument("unknown command " + a.command);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "crownsph: %s\n\n%s", e.what(), kUsage);
    return 1;
  }
  try {
    if (a.command == "diff") return cmd_diff(argc, argv);
    return a.command == "run" ? cmd_run(a) : cmd_info(a);
  } catch (const InputError& e) {
    report_error(e, true);
    return 2;
  } catch (const RunError& e) {
    report_error(e, false);
    return 3;
  } catch (const std::exception& e) {
    report_error(e, false);
    return 4;
  }
}
