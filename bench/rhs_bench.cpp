// crownsph benchmarks: neighbour search, each pass of the right-hand side, one full evaluation
// and one step of each integrator, in ns per fluid particle and per neighbour pair.
//
//   build/bench/crownsph_bench                       # all scenes, 1 and 2 threads
//   build/bench/crownsph_bench --benchmark_filter=dam_break_d0.01 --benchmark_repetitions=5
//
// Scenes: the DualSPHysics-like dam break (1 m x 2 m column in a 4 m x 3 m tank; pressure,
// artificial viscosity alpha = 0.02 and continuity only) at d0 = 0.01 and 0.005, and the
// paper's case 2 with all its terms, at their initial state (rhs/, rhs_cached/) and in a run
// (run/). `scaling/` evaluates the same dam break from 5 000 to 1 000 000 fluid particles on
// 2 threads, with the lists rebuilt (scaling/) and reused (scaling_cached/). Each scene is set up
// the first time a benchmark needs it, and its resident memory growth is reported as
// bytes/particle (fluid and wall); a step benchmark reports the integrator's own growth.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "crownsph/integrators/arkode_erk.hpp"
#include "crownsph/integrators/cvode_adams.hpp"
#include "crownsph/integrators/predictor_corrector.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/rhs/semidiscretisation.hpp"

using namespace crownsph;

namespace {

struct Setup {
  Scene scene;
  Layout layout;
  std::unique_ptr<RightHandSide> f;
  std::vector<double> y, yd;
  double bytes_per_particle = 0;  // resident memory added by the setup, per fluid + wall particle
};

// Resident set size of this process [bytes].
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

const std::vector<std::string> kDamBreakLikeForLike{
    "physics.viscosity=false", "physics.surface_tension=false", "physics.xsph=false",
    "physics.mls=false",       "physics.gravity=true",          "physics.alpha_pi=0.02",
    "physics.beta_pi=0.0"};

// The fluid particles in a random order (fixed seed): the memory order a long run drifts
// towards as the flow mixes particles that started side by side on the lattice.
void shuffle_fluid(FluidSet& f) {
  std::vector<std::size_t> perm(f.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(12345));
  for (auto* a : {&f.x, &f.y, &f.u, &f.v, &f.rho}) {
    std::vector<double> b(a->size());
    for (std::size_t k = 0; k < perm.size(); ++k) b[k] = (*a)[perm[k]];
    *a = std::move(b);
  }
}

std::shared_ptr<Setup> make(const std::string& name, std::vector<std::string> sets, bool shuffled) {
  const double rss0 = resident_bytes();
  auto s = std::make_shared<Setup>();
  s->scene = load_scene(std::string(CROWNSPH_SOURCE_DIR) + "/cases/" + name + ".toml", sets);
  s->layout = make_layout(s->scene);
  if (shuffled) shuffle_fluid(s->layout.fluid);
  s->f = std::make_unique<RightHandSide>(s->scene, s->layout);
  s->y.resize(s->f->state_size());
  s->yd.resize(s->f->state_size());
  pack_initial_state(s->layout.fluid, s->y.data());
  s->f->evaluate(0, s->y.data(), s->yd.data());  // warm up: allocation, first touch
  s->bytes_per_particle = (resident_bytes() - rss0) /
                          static_cast<double>(s->layout.fluid.size() + s->layout.walls.size());
  return s;
}

struct Case {
  std::string label, scene;
  std::vector<std::string> sets;
  bool shuffled = false;
  double run_from = 0.0;  // > 0: a run/ benchmark restarts from the state at this time [s]
};

// Scenes are built on first use and kept (so that a filtered run builds only what it needs,
// and no setup's memory is freed and reused under the next one's measurement).
std::shared_ptr<Setup> setup_of(const Case& c) {
  static std::map<std::string, std::shared_ptr<Setup>> cache;
  auto& s = cache[c.label];
  if (!s) s = make(c.scene, c.sets, c.shuffled);
  return s;
}

void report(benchmark::State& st, const Setup& s, double seconds_per_iter) {
  const double nf = static_cast<double>(s.layout.fluid.size());
  const double pairs = static_cast<double>(s.f->pairs());
  st.counters["fluid"] = nf;
  st.counters["pairs/particle"] = pairs / static_cast<double>(s.f->particles().targets());
  st.counters["ns/particle"] = 1e9 * seconds_per_iter / nf;
  st.counters["ns/pair"] = 1e9 * seconds_per_iter / pairs;
  st.counters["bytes/particle"] = s.bytes_per_particle;
}

// Time per pass and evaluation since `before`, over `evals` evaluations.
void pass_counters(benchmark::State& st, const Setup& s, const PassStats& before, double evals) {
  const PassStats& after = s.f->stats();
  const double nf = static_cast<double>(s.layout.fluid.size());
  for (std::size_t p = 0; p < after.runs.size(); ++p)
    if (after.runs[p] > before.runs[p])
      st.counters["ns/particle:" + after.names[p]] =
          1e9 * (after.seconds[p] - before.seconds[p]) / evals / nf;
}

// One evaluation at the scene's initial state. `rebuild`: with the Verlet lists rebuilt, as
// when particles have moved past the skin (rhs/); otherwise reusing them (rhs_cached/). What a
// run pays lies between, at its rebuild rate (run/).
void bench_rhs(benchmark::State& st, const Case& c, int threads, bool rebuild) {
  const auto s = setup_of(c);
  omp_set_num_threads(threads);
  s->f->evaluate(0, s->y.data(), s->yd.data());
  const PassStats before = s->f->stats();
  double total = 0;
  for (auto _ : st) {
    if (rebuild) s->f->invalidate_lists();
    const double t0 = omp_get_wtime();
    s->f->evaluate(0, s->y.data(), s->yd.data());
    const double dt = omp_get_wtime() - t0;
    st.SetIterationTime(dt);
    total += dt;
  }
  const double iters = static_cast<double>(st.iterations());
  report(st, *s, total / iters);
  pass_counters(st, *s, before, iters);
}

OdeProblem problem(Setup& s) {
  return semidiscretisation(s.scene, s.layout, *s.f);
}

void bench_step(benchmark::State& st, const Case& c, int threads, std::string method) {
  const auto s = setup_of(c);
  omp_set_num_threads(threads);
  const double rss0 = resident_bytes();
  std::unique_ptr<Integrator> in;
  const double dt = s->f->bounds(IntegratorSpec{}).min();
  if (method == "pc") {
    in = std::make_unique<PredictorCorrector>(problem(*s), s->y.data(), 0.0, dt);
  } else if (method == "erk") {
    ErkOptions o;
    o.dt_fixed = dt;
    in = std::make_unique<ArkodeErk>(problem(*s), s->y.data(), 0.0, o);
  } else {
    in = std::make_unique<CvodeAdams>(problem(*s), s->y.data(), 0.0, CvodeOptions{});
  }
  double t = 0, total = 0;
  long steps0 = 0;
  for (auto _ : st) {
    const long before = in->stats().steps;
    const double t0 = omp_get_wtime();
    while (in->stats().steps == before) in->advance_to(t += dt);  // at least one step
    const double w = omp_get_wtime() - t0;
    st.SetIterationTime(w / static_cast<double>(in->stats().steps - before));
    total += w;
    steps0 += in->stats().steps - before;
  }
  report(st, *s, total / static_cast<double>(steps0));
  st.counters["integrator bytes/fluid"] =
      (resident_bytes() - rss0) / static_cast<double>(s->layout.fluid.size());
  st.counters["evals/step"] =
      static_cast<double>(in->stats().rhs_evals) / static_cast<double>(in->stats().steps);
}

// Evaluations inside a run: the scene advanced by pc (adaptive step) to Case::run_from once
// (without MLS re-initialisation, which is a pass of its own); each iteration then restarts pc from
// that state and takes 50 steps, so that the Verlet lists are rebuilt as often as the flow makes
// them (plus once at the restart, which makes the figure an upper bound): ns per particle per
// evaluation, and rebuilds per evaluation. Both thread counts time the same 50 steps.
void bench_run(benchmark::State& st, const Case& c, int threads) {
  const auto s = setup_of(c);
  omp_set_num_threads(threads);
  struct Start {
    double t = 0, dt = 0;  // time and mean step of the run up to it [s]
    std::vector<double> y;
  };
  static std::map<std::string, Start> start;
  auto& [t_start, dt_start, y_start] = start[c.label];
  if (y_start.empty()) {
    PredictorCorrector in(problem(*s), s->y.data(), 0.0, 0.0);  // adaptive, as in a run
    in.advance_to(c.run_from);
    t_start = in.time();
    dt_start = in.stats().dt_mean();
    y_start.assign(in.state(), in.state() + s->y.size());
  }
  double total = 0;
  const long evals0 = s->f->evaluations(), rebuilds0 = s->f->rebuilds();
  const PassStats before = s->f->stats();
  for (auto _ : st) {
    PredictorCorrector in(problem(*s), y_start.data(), t_start, 0.0);
    const double t0 = omp_get_wtime();
    while (in.stats().steps < 50) in.advance_to(in.time() + 10 * dt_start);  // ~10 steps
    const double w = omp_get_wtime() - t0;
    st.SetIterationTime(w);  // one iteration = 50 steps; ns/particle is per evaluation
    total += w;
  }
  const double evals = static_cast<double>(s->f->evaluations() - evals0);
  report(st, *s, total / evals);
  pass_counters(st, *s, before, evals);
  st.counters["rebuilds/eval"] = static_cast<double>(s->f->rebuilds() - rebuilds0) / evals;
  st.counters["t"] = t_start;
}

void register_all() {
  std::vector<Case> cases{{"dam_break_d0.01", "dam_break", kDamBreakLikeForLike},
                          {"dam_break_d0.005", "dam_break", kDamBreakLikeForLike},
                          {"paper_case2_all_terms", "paper_case2", {}}};
  cases[0].run_from = 0.15;    // the surge running at ~4 m/s
  cases[2].run_from = 2.5e-4;  // 0.25 ms into the impact: the splash sheet forming
  cases[1].sets.push_back("resolution.d0=0.005");
  cases.push_back({"dam_break_d0.01_shuffled", "dam_break", kDamBreakLikeForLike, true});
  // delta-SPH's cost on top of every term (issue 17): the same run with each form.
  for (const char* form : {"molteni", "antuono", "fourtakas"})
    cases.push_back({std::string("paper_case2_all_terms_") + form,
                     "paper_case2",
                     {std::string("physics.density_diffusion=") + form},
                     false,
                     2.5e-4});
  // The surface forms' cost on top of every term (issue 47): csf and the pair tension (its own
  // pair pass over the band) against (7).
  for (const char* form : {"csf", "pairwise"})
    cases.push_back({std::string("paper_case2_all_terms_") + form,
                     "paper_case2",
                     {std::string("physics.surface_form=") + form},
                     false,
                     2.5e-4});
  // Particle shifting (issue 46), which replaces XSPH, against the same run without XSPH; and the
  // generalised walls.
  cases.push_back(
      {"paper_case2_all_terms_noxsph", "paper_case2", {"physics.xsph=false"}, false, 2.5e-4});
  cases.push_back({"paper_case2_all_terms_shifting",
                   "paper_case2",
                   {"physics.xsph=false", "physics.shifting=delta_plus"},
                   false,
                   2.5e-4});
  cases.push_back(
      {"paper_case2_all_terms_shifting_noale",
       "paper_case2",
       {"physics.xsph=false", "physics.shifting=delta_plus", "physics.shifting_ale=false"},
       false,
       2.5e-4});
  cases.push_back(
      {"paper_case2_all_terms_adami", "paper_case2", {"physics.wall_model=adami"}, false, 2.5e-4});
  for (const auto& c : cases) {
    for (int threads : {1, 2}) {
      const std::string suffix = "/threads:" + std::to_string(threads);
      for (const bool rebuild : {true, false})
        benchmark::RegisterBenchmark(
            ((rebuild ? "rhs/" : "rhs_cached/") + c.label + suffix).c_str(), bench_rhs, c, threads,
            rebuild)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
      if (c.run_from > 0)
        benchmark::RegisterBenchmark(("run/" + c.label + suffix).c_str(), bench_run, c, threads)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
      for (const std::string m : {"pc", "erk", "cvode"})
        benchmark::RegisterBenchmark(("step_" + m + "/" + c.label + suffix).c_str(), bench_step, c,
                                     threads, m)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    }
  }
  // Cost per particle against size: d0 = 0.02 ... 0.0014 m, 5 000 ... 1 020 000 fluid particles.
  for (const char* d0 : {"0.02", "0.014", "0.01", "0.005", "0.0025", "0.0014"}) {
    Case c{std::string("dam_break_d0=") + d0, "dam_break", kDamBreakLikeForLike};
    c.sets.push_back(std::string("resolution.d0=") + d0);
    for (const bool rebuild : {true, false})  // scaling_cached/: the lists reused, as in a run
      benchmark::RegisterBenchmark(
          ((rebuild ? "scaling/" : "scaling_cached/") + c.label + "/threads:2").c_str(), bench_rhs,
          c, 2, rebuild)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Every allocation above 64 kB gets its own pages and returns them when freed, so that the
  // resident-memory growth of a setup or an integrator is its own, not a reuse of freed heap
  // (glibc's default threshold adapts upwards after a free and would hide repeated setups).
  mallopt(M_MMAP_THRESHOLD, 64 * 1024);
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
