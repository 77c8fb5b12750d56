#include "crownsph/run/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "crownsph/analysis/diagnostics.hpp"
#include "crownsph/analysis/probes.hpp"
#include "crownsph/error.hpp"
#include "crownsph/integrators/erk_tables.hpp"
#include "crownsph/integrators/factory.hpp"
#include "crownsph/io/file.hpp"
#include "crownsph/io/output.hpp"
#include "crownsph/parallel/decomposition.hpp"
#include "crownsph/parallel/thread_governor.hpp"
#include "crownsph/rhs/semidiscretisation.hpp"
#include "crownsph/version.hpp"

namespace crownsph {

namespace fs = std::filesystem;

void check_integrator_choice(const Scene& s) {
  const auto& in = s.integrator;
  if (in.method != "arkode-erk") return;
  try {
    erk_table(in.table);
  } catch (const std::invalid_argument& e) {
    s.fail("integrator.table", e.what());
  }
}

Simulation::Simulation(const Scene& scene) : scene_(scene), layout_(make_layout(scene)) {
  rhs_ = std::make_unique<RightHandSide>(scene, layout_);
}

double Simulation::initial_step_bound() {
  const std::size_t nf = layout_.fluid.size();
  std::vector<double> y(5 * nf), yd(5 * nf);
  pack_initial_state(layout_.fluid, y.data());
  rhs_->evaluate(0.0, y.data(), yd.data());
  const auto& ig = scene_.integrator;
  return rhs_->bounds(ig).min();
}

void Simulation::check_step_count() {
  if (scene_.integrator.dt > 0) return;
  const double dt = initial_step_bound(), end = scene_.output.end_time;
  const double steps = end / dt, limit = static_cast<double>(scene_.limits.max_steps);
  if (!(steps <= limit)) {
    std::ostringstream m;
    m << std::setprecision(3) << "reaching " << end << " s with the explicit step bound at t = 0, "
      << dt << " s, needs ~" << steps << " steps, above limits.max_steps = " << limit;
    scene_.fail("output.end_time", m.str());
  }
}

namespace {

DiagnosticsSpec diagnostics_spec(const Scene& s) {
  DiagnosticsSpec d;
  const bool g_on = s.physics.gravity;
  d.rho0 = s.fluid.rho0;
  d.c = s.fluid.c;
  d.gx = g_on ? s.fluid.gravity_x : 0.0;
  d.gy = g_on ? s.fluid.gravity : 0.0;
  d.crown = s.output.crown;
  d.drop = s.output.drop;
  d.sheet = s.output.sheet;
  d.film_level = s.domain.y_min + s.film.thickness;
  d.bottom = s.domain.y_min;
  return d;
}

}  // namespace

Frame Simulation::make_frame(const double* y, double t, long step, double dt) {
  rhs_->prepare(y);  // wall values and pressures of this state
  const auto& P = rhs_->particles();
  const std::size_t n = P.nf + P.nw;
  Frame f;
  f.time = t;
  f.step = step;
  f.dt = dt;
  f.id.resize(n);
  f.kind.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.id[i] = static_cast<std::int64_t>(i);
    f.kind[i] = static_cast<std::uint8_t>(P.kind[i]);
  }
  f.x.assign(P.x.begin(), P.x.begin() + n);
  f.y.assign(P.y.begin(), P.y.begin() + n);
  const GhostSpec& g = layout_.ghosts;  // frames hold positions inside the periodic box
  for (std::size_t i = 0; i < P.nf; ++i) f.x[i] = g.wrap(0, f.x[i]), f.y[i] = g.wrap(1, f.y[i]);
  f.u.assign(P.u.begin(), P.u.begin() + n);
  f.v.assign(P.v.begin(), P.v.begin() + n);
  f.rho.assign(P.rho.begin(), P.rho.begin() + n);
  f.p.assign(P.p.begin(), P.p.begin() + n);
  return f;
}

void fluid_state_from_frame(const Frame& f, const Layout& layout, const std::string& dir,
                            double* y) {
  const std::size_t nf = layout.fluid.size();
  std::size_t fluid = 0;
  for (auto k : f.kind) fluid += (k == 0);
  if (fluid != nf || f.size() != nf + layout.walls.size())
    throw SystemError(dir + ": the frame at t = " + std::to_string(f.time) + " s holds " +
                      std::to_string(fluid) + " fluid particles, the scene makes " +
                      std::to_string(nf));
  for (std::size_t i = 0; i < nf; ++i) {
    y[i] = f.x[i];
    y[nf + i] = f.y[i];
    y[2 * nf + i] = f.u[i];
    y[3 * nf + i] = f.v[i];
    y[4 * nf + i] = f.rho[i];
  }
}

namespace {

// The steps between MLS re-initialisations in the step hook (10), 0 where there are none (MLS
// off, or at fixed times).
int mls_every(const PhysicsSpec& p) {
  return p.mls && !(p.mls_interval > 0) ? p.mls_every : 0;
}

// The first multiple of dt after t (t itself counts as reached to 1e-12 relative).
double next_multiple(double t, double dt) {
  return (std::floor(t / dt * (1 + 1e-12)) + 1) * dt;
}

// Thrown by the step hook when a stop signal arrived.
struct Interrupted {
  int signal;
};

// The last complete frame of an output folder as a start point and fluid state.
StartPoint load_resume_point(const std::string& dir, const Layout& layout, std::vector<double>& y) {
  const std::size_t frames = count_frames(dir);
  if (frames == 0) return {};  // killed before its first frame: start afresh
  const Frame f = read_frame(dir, frames - 1);
  fluid_state_from_frame(f, layout, dir, y.data());
  return {f.time, f.step, f.dt};
}

// Where a run starts: afresh, or (resume) from the last complete frame of its folder, which the
// root reads and every process receives. A resume killed before any frame past t = 0 simply
// starts again.
StartPoint start_point(const RunOptions& opt, const Layout& layout, std::vector<double>& y) {
  const Communicator& comm = opt.comm;
  StartPoint start;
  std::string failed;
  if (comm.root() && opt.resume && fs::exists(opt.out_dir + "/particles.h5")) {
    try {
      start = load_resume_point(opt.out_dir, layout, y);
    } catch (const SystemError& e) {
      failed = e.what();
    }
  }
  failed = comm.first_message(failed);
  if (!failed.empty()) throw SystemError(failed);
  std::vector<double> s{start.t, static_cast<double>(start.steps), start.dt};
  comm.broadcast(s);
  start = {s[0], static_cast<long>(s[1]), s[2]};
  if (!(start.t > 0)) return {};
  comm.broadcast(y);
  return start;
}

}  // namespace

namespace {

// This process's share of a run split over processes (parallel/decomposition.hpp): its
// particles as a layout, the right-hand side over them, and the way to the global state. On one
// process it is the whole run: the Simulation's layout and right-hand side.
class Share {
 public:
  Share(const Scene& scene, const Layout& global, RightHandSide& whole, const Communicator& comm,
        const double* y_global)
      : comm_(comm), global_(global), whole_(whole) {
    if (comm.alone()) return;
    dec_ = decompose(global_, y_global, comm_);
    if (!dec_.every_slab_holds_fluid())
      throw InputError(scene.file, 0, "mpirun -np " + std::to_string(comm.size()),
                       "the fluid's lattice columns give fewer than " +
                           std::to_string(comm.size()) +
                           " slabs that hold particles: run on fewer processes");
    local_ = local_layout(global_, dec_, y_global);
    rhs_ = std::make_unique<RightHandSide>(scene, local_, comm);
  }
  const Communicator& comm() const { return comm_; }
  std::size_t global_fluid() const { return global_.fluid.size(); }
  const Layout& layout() const { return rhs_ ? local_ : global_; }
  RightHandSide& rhs() { return rhs_ ? *rhs_ : whole_; }
  // Global numbers of the own fluid particles (null on one process: they are the indices).
  const std::vector<std::size_t>* ids() const { return rhs_ ? &dec_.fluid : nullptr; }
  std::vector<double> part(const double* y_global) const {
    if (!rhs_) return {y_global, y_global + 5 * global_.fluid.size()};
    return local_part(y_global, dec_);
  }
  // The global state from every process's part y: on the root (null elsewhere). Collective.
  const double* global(const double* y) {
    if (!rhs_) return y;
    const double t0 = omp_get_wtime();
    gathered_ = gather_state(y, dec_, comm_);
    gather_seconds_ += omp_get_wtime() - t0;
    return comm_.root() ? gathered_.data() : nullptr;
  }
  double gather_seconds() const { return gather_seconds_; }
  // Whether a fluid particle lies more than `limit` [m] outside its slab, or the slabs now hold
  // counts (by the particles' x) whose largest exceeds the mean by more than the factor
  // `imbalance`. Collective.
  bool migration_due(const double* y, double limit, double imbalance) const {
    if (!rhs_) return false;
    return comm_.max(slab_overshoot(y, dec_, global_.ghosts, comm_)) > limit ||
           slab_imbalance(y, dec_, global_.ghosts, comm_) > imbalance;
  }
  // New slabs of equal counts for the state y (the parts of every process): this process's
  // new part, or nothing where the new slabs would leave a process without fluid (ties of x:
  // the slabs stay). Collective; every process sees the whole state once.
  std::optional<std::vector<double>> migrate(const double* y) {
    std::vector<double> g = gather_state(y, dec_, comm_);
    comm_.broadcast(g);
    Decomposition d = decompose(global_, g.data(), comm_);
    if (!d.every_slab_holds_fluid()) return {};
    dec_ = std::move(d);
    local_ = local_layout(global_, dec_, g.data());  // in place: rhs_ keeps referring to it
    rhs_->repartition();
    return local_part(g.data(), dec_);
  }

 private:
  Communicator comm_;
  const Layout& global_;
  RightHandSide& whole_;
  Decomposition dec_;
  Layout local_;
  std::unique_ptr<RightHandSide> rhs_;
  std::vector<double> gathered_;
  double gather_seconds_ = 0;
};

// What a run over processes sent (docs/performance.md, "Over processes"), per evaluation of f.
void record_traffic(RunResult& r, const Communicator::Traffic& t0, Share& share,
                    const Communicator& comm) {
  const Communicator::Traffic t = Communicator::traffic();
  const double evals = std::max(1.0, static_cast<double>(share.rhs().evaluations()));
  std::vector<double> sums{share.rhs().ghosts().mean_halo(), t.bytes - t0.bytes,
                           static_cast<double>(t.exchanges - t0.exchanges)};
  comm.sum(sums);
  r.halo_fraction = sums[0] / static_cast<double>(share.global_fluid());
  r.bytes_per_evaluation = sums[1] / evals;
  r.exchanges_per_evaluation = sums[2] / evals;
  r.collectives_per_evaluation = static_cast<double>(t.collectives - t0.collectives) / evals;
  r.gather_seconds = share.gather_seconds();
}

// One run in progress: what its step hooks and frames need. Simulation::run wires it to an
// integrator; each hook below is one concern of what happens after an accepted step.
class RunInProgress {
 public:
  // `out`: null on every process but the root, which alone writes.
  RunInProgress(const Scene& scene, const Layout& layout, Share& share, const RunOptions& opt,
                RunResult& result, OutputWriter* out, double t_start,
                const std::function<Frame(const double*, double, long, double)>& make_frame)
      : scene_(scene),
        layout_(layout),
        share_(share),
        opt_(opt),
        result_(result),
        out_(out),
        t_start_(t_start),
        make_frame_(make_frame),
        mls_every_(mls_every(scene.physics)),
        probes_(scene.probes, layout.d0, Kernel(layout.h, scene.kernel)),
        diagnostics_spec_(diagnostics_spec(scene)) {}

  // OdeProblem::after_step: the hooks in order; true if MLS edited the state.
  bool after_step(double t, double* y, long step) {
    check_limits(t, step);
    check_blow_up(t, y, step);
    const bool edited = reinitialise_density(y, step);
    sample_probes(t, y);
    report_progress(t, step);
    check_signal();
    return edited;
  }

  // Accepted steps, one row each, into steps.csv; appended at each frame (a checked write).
  void log_step(double t, double dt, double err, bool limited, long rejected) {
    if (!out_) return;  // every process takes the same steps: the root logs them
    std::ostringstream r;
    r << std::setprecision(12) << t << ',' << dt << ',' << err << ',' << limited << ',' << rejected
      << '\n';
    steps_ += r.str();
  }
  void open_step_log(bool resume) {
    if (!out_) return;
    step_log_ = AppendFile(opt_.out_dir + "/steps.csv", !resume);
    if (!resume)
      step_log_.append(
          "t [s],dt [s],error_estimate [-],stability_limited [0/1],rejected_before [-]\n");
  }

  // probes.csv (analysis/probes.hpp): a row at the first accepted step at or after each
  // k probe_interval, at that step's own time, so that sampling never shortens a step.
  // Collective. A resumed run drops the rows after the frame it resumes from.
  void open_probe_log(double t_resume) {
    if (t_resume > 0) next_probe_ = next_multiple(t_resume, scene_.output.probe_interval);
    if (probes_.size() == 0 || !out_) return;
    const std::string path = opt_.out_dir + "/probes.csv";
    std::string header = "t [s]";
    for (const auto& p : scene_.probes) header += "," + p.name + " [Pa]";
    std::string kept = header + "\n";
    if (t_resume > 0) {
      std::ifstream in(path);
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line) && !in.eof())
        if (std::strtod(line.c_str(), nullptr) <= t_resume * (1 + 1e-12)) kept += line + "\n";
    }
    write_file_atomically(path, kept);
    probe_log_ = AppendFile(path, false);
  }
  void sample_probes(double t, const double* y) {
    if (probes_.size() == 0 || t < next_probe_ * (1 - 1e-12)) return;
    next_probe_ = next_multiple(t, scene_.output.probe_interval);
    const std::size_t nf = share_.layout().fluid.size();
    std::vector<double> sums =
        probes_.sums({y, y + nf, y + 4 * nf, nf, share_.rhs().params(), layout_.ghosts});
    share_.comm().sum(sums);
    if (!out_) return;
    std::ostringstream r;
    r << std::setprecision(10) << t;
    for (double p : probes_.readings(sums)) r << ',' << p;
    probe_rows_ += r.str() + '\n';
  }

  // A frame and its diagnostics row, of this process's part y of the state. Collective: a
  // write that fails on the root stops every process.
  void frame(const double* y, double t, long step, double dt) {
    const double* g = share_.global(y);
    std::string failed;
    if (out_) {
      try {
        flush_step_log();
        if (!probe_rows_.empty()) probe_log_.append(probe_rows_);
        probe_rows_.clear();
        out_->write_frame(make_frame_(g, t, step, dt));
        out_->write_diagnostics(diagnostics_csv_row(diagnostics(g, t, step, dt)));
      } catch (const SystemError& e) {
        failed = e.what();
      }
    }
    failed = share_.comm().first_message(failed);
    if (!failed.empty()) throw SystemError(failed);
  }
  // The state an integrator reached when the run stopped early, if finite enough to write.
  void last_frame(const Integrator& in) {
    const double* y = in.state();
    const std::size_t nf = share_.layout().fluid.size();
    bool finite = true;
    for (std::size_t k = 0; k < 2 * nf && finite; ++k) finite = std::isfinite(y[k]);
    if (share_.comm().all(finite)) frame(y, in.time(), in.stats().steps, in.stats().last_dt);
  }
  void flush_step_log() {
    if (steps_.empty()) return;
    step_log_.append(steps_);
    steps_.clear();
  }

 private:
  void check_limits(double t, long step) const {
    if (step > scene_.limits.max_steps)
      throw RunError("stopped at t = " + std::to_string(t) + " s: limits.max_steps = " +
                     std::to_string(scene_.limits.max_steps) + " steps taken");
  }
  void check_blow_up(double t, const double* y, long step) const {
    const auto bad = find_blow_up(share_.layout(), y, scene_.fluid.rho0,
                                  scene_.limits.max_density_deviation, share_.ids());
    const std::string first = share_.comm().first_message(bad ? *bad : std::string());
    if (!first.empty()) {
      std::ostringstream s;
      s << "unstable at t = " << std::setprecision(6) << t << " s, step " << step << ": " << first;
      throw RunError(s.str());
    }
  }
  // MLS (10) every mls_every accepted steps, counted from the run's start (so a resume keeps
  // the schedule).
  bool reinitialise_density(double* y, long step) {
    if (mls_every_ <= 0 || step % mls_every_ != 0) return false;
    share_.rhs().reinitialise_density(y);
    ++result_.mls_applications;
    return true;
  }
  void report_progress(double t, long step) const {
    if (opt_.on_progress)
      opt_.on_progress({t, scene_.output.end_time, step, omp_get_wtime() - t_start_});
  }
  // Every process stops at the same step, whichever of them the signal reached.
  void check_signal() const {
    const int s = share_.comm().max(opt_.stop_signal ? opt_.stop_signal->load() : 0);
    if (s != 0) throw Interrupted{s};
  }
  DiagnosticsRow diagnostics(const double* y, double t, long step, double dt) const {
    DiagnosticsRow row = diagnose(layout_, y, diagnostics_spec_);
    row.t = t;
    row.step = step;
    row.dt = dt;
    row.wall_time = omp_get_wtime() - t_start_;
    return row;
  }

  const Scene& scene_;
  const Layout& layout_;  // of the whole run: diagnostics see the global state
  Share& share_;
  const RunOptions& opt_;
  RunResult& result_;
  OutputWriter* out_;
  double t_start_;
  const std::function<Frame(const double*, double, long, double)>& make_frame_;
  int mls_every_;
  AppendFile step_log_;
  std::string steps_;  // rows not yet appended
  Probes probes_;
  DiagnosticsSpec diagnostics_spec_;  // what every frame's diagnostics row measures
  double next_probe_ = 0;             // [s]
  AppendFile probe_log_;
  std::string probe_rows_;  // rows not yet appended
};

// The message and exit status of a run that stopped early.
void stopped(RunResult& r, const std::string& status, const std::string& message, int code) {
  r.status = status;
  r.message = message;
  r.exit_code = code;
}

}  // namespace

// One pass over the sorted output times, the MLS times k dmls taken in order beside them.
std::vector<Stop> stop_schedule(const std::vector<double>& outputs, double dmls, double after) {
  std::vector<Stop> stops;
  const double end = outputs.empty() ? after : outputs.back();
  const double tol = 1e-9 * dmls;
  long k = dmls > 0 ? std::max(1L, static_cast<long>(std::ceil((after - tol) / dmls))) : 0;
  // The next MLS time before the end (infinity when none is left).
  auto next_mls = [&] {
    const double t = static_cast<double>(k) * dmls;
    return dmls > 0 && t < end - tol ? t : std::numeric_limits<double>::infinity();
  };
  for (double t : outputs) {
    if (!(t > after * (1 + 1e-12))) continue;  // written before the resume point
    for (double m = next_mls(); m < t - tol; ++k, m = next_mls())
      stops.push_back({std::abs(m - after) <= tol ? after : m, false, true});  // no sliver
    const bool mls = std::abs(next_mls() - t) <= tol;  // an output time: the user's time
    if (mls) ++k;
    stops.push_back({t, true, mls});
  }
  return stops;
}

void Simulation::open_output(OutputWriter& out) const {
  out.attribute("d0 [m]", layout_.d0);
  out.attribute("h [m]", layout_.h);
  out.attribute("symmetry_plane", layout_.symmetry_plane ? 1.0 : 0.0);
  const GhostSpec& g = layout_.ghosts;  // 0: not periodic
  out.attribute("period_x [m]", g.periodic_x ? g.length_x() : 0.0);
  out.attribute("period_y [m]", g.periodic_y ? g.length_y() : 0.0);
  out.attribute("rho0 [kg/m^3]", scene_.fluid.rho0);
  out.attribute("c [m/s]", scene_.fluid.c);
  out.attribute("U [m/s]", scene_.derived.U > 0 ? scene_.derived.U : 1.0);
  out.attribute("film_top [m]", scene_.film.present ? scene_.domain.y_min + scene_.film.thickness
                                                    : scene_.domain.y_min);
}

RunResult Simulation::run(const RunOptions& opt) {
  const double t_start = omp_get_wtime();
  ThreadGovernor threads(omp_get_max_threads(), opt.adaptive_threads);
  threads.on_change = opt.on_note;
  RunResult result;
  result.status = "running";
  result.max_threads = threads.max_threads();
  result.cores = threads.cores();
  const Communicator& comm = opt.comm;
  result.processes = comm.size();
  const Communicator::Traffic traffic0 = Communicator::traffic();
  std::vector<double> y0(5 * layout_.fluid.size());
  const StartPoint start = start_point(opt, layout_, y0);
  const bool resume = start.t > 0;
  if (resume) result.resumed_from = start.t;
  if (!resume) pack_initial_state(layout_.fluid, y0.data());
  Share share(scene_, layout_, *rhs_, comm, y0.data());  // before anything is written
  std::optional<OutputWriter> out;                       // the root writes every file
  if (comm.root()) {
    if (!resume) write_file_atomically(opt.out_dir + "/scene.toml", scene_.source);
    write_summary(opt.out_dir, scene_, layout_, result);
    out.emplace(opt.out_dir, resume, diagnostics_csv_header(layout_.axisymmetric));
    open_output(*out);
  }
  const std::function<Frame(const double*, double, long, double)> frame_of =
      [this](const double* y, double t, long step, double dt) {
        return make_frame(y, t, step, dt);
      };
  RightHandSide& f = share.rhs();
  RunInProgress run(scene_, layout_, share, opt, result, out ? &*out : nullptr, t_start, frame_of);

  OdeProblem pb = semidiscretisation(scene_, share.layout(), f);
  pb.rhs = [&f, &threads](double t, const double* y, double* yd) {
    threads.update();  // the cores other processes leave free (thread_governor.hpp)
    f.evaluate(t, y, yd);
  };
  if (scene_.integrator.step_log) {
    run.open_step_log(resume);
    pb.step_log = [&run](double t, double dt, double err, bool limited, long rejected) {
      run.log_step(t, dt, err, limited, rejected);
    };
  }
  pb.after_step = [&run](double t, double* y, long step) { return run.after_step(t, y, step); };
  run.open_probe_log(start.t);

  std::vector<double> y = share.part(y0.data());
  check_integrator_choice(scene_);
  // MLS every K steps edits the state in the step hook; at fixed times the run restarts instead.
  auto integrator =
      make_integrator(scene_.integrator, pb, y.data(), start, mls_every(scene_.physics) > 0);
  const double mls_interval = scene_.physics.mls ? scene_.physics.mls_interval : 0.0;
  try {
    if (!resume) {
      run.sample_probes(0.0, y.data());
      run.frame(y.data(), 0.0, 0, 0.0);
    }
    const std::vector<Stop> stops = stop_schedule(scene_.output.times, mls_interval, start.t);
    for (const Stop& stop : stops) {
      integrator->advance_to(stop.t);
      if (stop.output)  // before the MLS of the same time (docs/model.md)
        run.frame(integrator->state(), integrator->time(), integrator->stats().steps,
                  integrator->stats().last_dt);
      if (stop.mls) {  // MLS (10) at a fixed time, and every method starts afresh
        y.assign(integrator->state(), integrator->state() + y.size());
        f.reinitialise_density(y.data());
        integrator->restart(y.data());
        ++result.mls_applications;
      }
      // Over processes: new slabs at a frame once a particle has drifted far from its own.
      if (stop.output && &stop != &stops.back() && integrator->resizable() &&
          share.migration_due(integrator->state(), opt.migrate_overshoot * layout_.h,
                              opt.rebalance)) {
        if (auto part = share.migrate(integrator->state())) {
          y = std::move(*part);
          integrator->resize(y.data(), y.size(),
                             semidiscretisation(scene_, share.layout(), f).scale);
          ++result.migrations;
        }
      }
    }
    result.status = "finished";
  } catch (const Interrupted& i) {
    std::ostringstream s;
    s << "interrupted by signal " << i.signal << " at t = " << std::setprecision(6)
      << integrator->time() << " s, step " << integrator->stats().steps
      << "; continue with --resume " << opt.out_dir;
    stopped(result, "interrupted", s.str(), 128 + i.signal);
    run.last_frame(*integrator);
  } catch (const RunError& e) {
    std::string m = e.what();
    if (m.rfind("unstable at", 0) != 0 && m.rfind("stopped at", 0) != 0) {  // say when
      std::ostringstream s;
      s << "integrator " << integrator->name() << " failed at t = " << std::setprecision(6)
        << integrator->time() << " s, step " << integrator->stats().steps << ": " << m;
      m = s.str();
    }
    stopped(result, "unstable", m, 3);
    run.last_frame(*integrator);
  } catch (const SystemError& e) {  // a write failed: every file keeps its last complete state
    stopped(result, "failed",
            std::string(e.what()) + "; every frame written before is kept: once the cause is " +
                "gone, continue with crownsph run --resume " + opt.out_dir,
            4);
  }
  result.stats = integrator->stats();
  result.wall_seconds = omp_get_wtime() - t_start;
  result.list_rebuilds = f.rebuilds();
  result.seconds_at_threads = threads.seconds_at();
  const auto& ps = f.stats();
  for (std::size_t p = 0; p < ps.seconds.size(); ++p)
    if (p != kPassMls) result.rhs_seconds += ps.seconds[p];
  result.term_counters = f.term_counters();
  if (!comm.alone()) record_traffic(result, traffic0, share, comm);
  std::vector<long> counts;  // over every process
  for (const auto& [name, n] : result.term_counters) counts.push_back(n);
  comm.sum(counts);
  for (std::size_t k = 0; k < counts.size(); ++k) result.term_counters[k].second = counts[k];
  if (!comm.root()) return result;
  try {
    run.flush_step_log();
    write_summary(opt.out_dir, scene_, layout_, result);
  } catch (const SystemError&) {
    if (result.exit_code != 4) throw;  // the summary keeps its last complete state ("running")
  }
  return result;
}

double estimate_memory_bytes(const Scene& s, const Layout& L) {
  const double nf = static_cast<double>(L.fluid.size()), nw = static_cast<double>(L.walls.size());
  const double all = (nf + nw) * (L.symmetry_plane ? 2.0 : 1.0);
  ParticleArrays probe;  // the arrays of the model and of the terms the scene turns on
  make_terms(s, probe);
  const double per_particle = static_cast<double>(probe.arrays() * 8 + 1);
  const double arrays = all * per_particle + (nf + nw) * 12;  // ParticleArrays, cell list
  // NeighbourList: room for every candidate of the 5 x 5 cells of size h, 25 (h/d0)^2 per
  // particle (about twice the pairs), 20 bytes each (j, W, F).
  const double hd = L.h / L.d0;
  const double pairs = (nf + nw) * 25 * hd * hd * (4 + 2 * 8);
  const double layout = nf * 5 * 8 + nw * (6 * 8 + 5);
  // State-sized vectors, as measured (docs/performance.md): pc 4, ERK (Dormand-Prince) 15,
  // CVODE Adams 16.
  const double vectors = s.integrator.method == "pc"           ? 4
                         : s.integrator.method == "arkode-erk" ? 15
                                                               : 16;
  return arrays + pairs + layout + vectors * 5 * 8 * nf + 64e6;  // + libraries, buffers
}

namespace {
std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      o += '\\', o += c;
    else if (c == '\n')
      o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20)
      o += ' ';
    else
      o += c;
  }
  return o + "\"";
}
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}
}  // namespace

void write_summary(const std::string& dir, const Scene& s, const Layout& L, const RunResult& r) {
  std::ostringstream j;
  const auto& st = r.stats;
  std::size_t n_r = 0;
  for (auto k : L.walls.kind) n_r += (k == Kind::WallR);
  j << "{\n  \"crownsph_version\": " << json_str(kVersion)
    << ",\n  \"git_commit\": " << json_str(kGitCommit)
    << ",\n  \"scene_file\": " << json_str(s.file) << ",\n  \"status\": " << json_str(r.status)
    << ",\n  \"message\": " << json_str(r.message) << ",\n  \"exit_code\": " << r.exit_code
    << ",\n  \"resumed_from\": " << (r.resumed_from >= 0 ? num(r.resumed_from) : "null")
    << ",\n  \"particles\": {\"fluid\": " << L.fluid.size() << ", \"wall_R\": " << n_r
    << ", \"wall_I\": " << L.walls.size() - n_r
    << "},\n  \"derived\": {\"U [m/s]\": " << num(s.derived.U) << ", \"We\": " << num(s.derived.We)
    << ", \"Oh\": " << num(s.derived.Oh) << ", \"H_star\": " << num(s.derived.H_star)
    << ", \"h [m]\": " << num(L.h) << ", \"c [m/s]\": " << num(s.fluid.c)
    << ", \"mu [Pa s]\": " << num(s.fluid.mu)
    << ", \"film_thickness [m]\": " << num(s.film.thickness) << ", \"drop_center [m]\": ["
    << num(s.drop.center[0]) << ", " << num(s.drop.center[1]) << "]"
    << "},\n  \"integrator\": " << json_str(s.integrator.method)
    << ",\n  \"threads\": " << r.max_threads << ",\n  \"cores\": " << r.cores
    << ",\n  \"processes\": " << r.processes << ",\n  \"migrations\": " << r.migrations
    << ",\n  \"halo_fraction\": " << num(r.halo_fraction)
    << ",\n  \"halo_bytes_per_evaluation\": " << num(r.bytes_per_evaluation)
    << ",\n  \"halo_messages_per_evaluation\": " << num(r.exchanges_per_evaluation)
    << ",\n  \"collectives_per_evaluation\": " << num(r.collectives_per_evaluation)
    << ",\n  \"gather_time_s\": " << num(r.gather_seconds) << ",\n  \"seconds_on_threads\": {";
  for (std::size_t n = 1; n < r.seconds_at_threads.size(); ++n)
    j << (n > 1 ? ", " : "") << '"' << n << "\": " << num(r.seconds_at_threads[n]);
  j << "},\n  \"steps\": " << st.steps << ",\n  \"rhs_evals\": " << st.rhs_evals
    << ",\n  \"error_test_failures\": " << st.error_test_failures
    << ",\n  \"stability_limited_steps\": " << st.stability_limited_steps
    << ",\n  \"dt_min\": " << num(st.dt_min) << ",\n  \"dt_mean\": " << num(st.dt_mean())
    << ",\n  \"dt_max\": " << num(st.dt_max) << ",\n  \"mls_applications\": " << r.mls_applications
    << ",\n  \"list_rebuilds\": " << r.list_rebuilds << ",\n  \"term_counters\": {";
  for (std::size_t k = 0; k < r.term_counters.size(); ++k)
    j << (k > 0 ? ", " : "") << json_str(r.term_counters[k].first) << ": "
      << r.term_counters[k].second;
  j << "}"
    << ",\n  \"wall_time_s\": " << num(r.wall_seconds)
    << ",\n  \"rhs_time_s\": " << num(r.rhs_seconds) << ",\n  \"scene\": " << json_str(s.source)
    << "\n}\n";
  write_file_atomically(dir + "/summary.json", j.str());
}

}  // namespace crownsph
