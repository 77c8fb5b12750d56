// crownsph benchmarks: neighbour search, each pass of the right-hand side, one full evaluation
// and one step of each integrator, in ns per fluid particle and per neighbour pair.
//
//   build/bench/crownsph_bench                       # all scenes, 1 and 2 threads
//   build/bench/crownsph_bench --benchmark_filter=dam_break_d0.01 --benchmark_repetitions=5
//
// Scenes: the DualSPHysics-like dam break (1 m x 2 m column in a 4 m x 3 m tank; pressure,
// artificial viscosity alpha = 0.02 and continuity only) at d0 = 0.01 and 0.005, and the
// paper's case 2 with all its terms, all at their initial state.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <memory>
#include <string>
#include <vector>

#include "crownsph/integrators/arkode_erk.hpp"
#include "crownsph/integrators/cvode_adams.hpp"
#include "crownsph/integrators/predictor_corrector.hpp"
#include "crownsph/rhs.hpp"

using namespace crownsph;

namespace {

struct Setup {
  Scene scene;
  Layout layout;
  std::unique_ptr<RightHandSide> f;
  std::vector<double> y, yd;
};

const std::vector<std::string> kDamBreakLikeForLike{
    "physics.viscosity=false", "physics.surface_tension=false", "physics.xsph=false",
    "physics.mls=false",       "physics.gravity=true",          "physics.alpha_pi=0.02",
    "physics.beta_pi=0.0"};

std::shared_ptr<Setup> make(const std::string& name, std::vector<std::string> sets) {
  auto s = std::make_shared<Setup>();
  s->scene = load_scene(std::string(CROWNSPH_SOURCE_DIR) + "/cases/" + name + ".toml", sets);
  s->layout = make_layout(s->scene);
  s->f = std::make_unique<RightHandSide>(model_params(s->scene, s->layout), s->layout);
  s->y.resize(s->f->state_size());
  s->yd.resize(s->f->state_size());
  pack_initial_state(s->layout.fluid, s->y.data());
  s->f->evaluate(0, s->y.data(), s->yd.data());  // warm up: allocation, first touch
  return s;
}

void report(benchmark::State& st, const Setup& s, double seconds_per_iter) {
  const double nf = static_cast<double>(s.layout.fluid.size());
  const double pairs = static_cast<double>(s.f->neighbours().pairs());
  st.counters["fluid"] = nf;
  st.counters["pairs/particle"] = pairs / static_cast<double>(s.f->particles().targets());
  st.counters["ns/particle"] = 1e9 * seconds_per_iter / nf;
  st.counters["ns/pair"] = 1e9 * seconds_per_iter / pairs;
}

void bench_rhs(benchmark::State& st, std::shared_ptr<Setup> s, int threads) {
  omp_set_num_threads(threads);
  s->f->evaluate(0, s->y.data(), s->yd.data());
  const PassStats before = s->f->stats();
  double total = 0;
  for (auto _ : st) {
    const double t0 = omp_get_wtime();
    s->f->evaluate(0, s->y.data(), s->yd.data());
    const double dt = omp_get_wtime() - t0;
    st.SetIterationTime(dt);
    total += dt;
  }
  const double iters = static_cast<double>(st.iterations());
  report(st, *s, total / iters);
  const PassStats& after = s->f->stats();
  const double nf = static_cast<double>(s->layout.fluid.size());
  for (int p = 0; p < kPassCount; ++p) {
    const long runs = after.runs[p] - before.runs[p];
    if (runs > 0)
      st.counters[std::string("ns/particle:") + kPassNames[p]] =
          1e9 * (after.seconds[p] - before.seconds[p]) / iters / nf;
  }
}

OdeProblem problem(Setup& s) {
  OdeProblem pb;
  pb.size = s.y.size();
  pb.rhs = [&s](double t, const double* y, double* yd) { s.f->evaluate(t, y, yd); };
  const auto& ig = s.scene.integrator;
  pb.cfl = ig.cfl;
  pb.stable_dt = [&s, ig] {
    return s.f->bounds(ig.cfl, ig.force_coeff, ig.viscous_coeff, ig.capillary_coeff).min();
  };
  const std::size_t n = s.layout.fluid.size();
  pb.scale.resize(pb.size);
  for (std::size_t k = 0; k < pb.size; ++k)
    pb.scale[k] = k < 2 * n   ? s.scene.d0
                  : k < 4 * n ? std::max(s.scene.derived.U, 1e-3)
                              : s.scene.fluid.rho0;
  return pb;
}

void bench_step(benchmark::State& st, std::shared_ptr<Setup> s, int threads, std::string method) {
  omp_set_num_threads(threads);
  std::unique_ptr<Integrator> in;
  const double dt = s->f->bounds(0.3, 0.25, 0.125, 0.25).min();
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
  st.counters["evals/step"] =
      static_cast<double>(in->stats().rhs_evals) / static_cast<double>(in->stats().steps);
}

void register_all() {
  struct Case {
    std::string label, scene;
    std::vector<std::string> sets;
  };
  std::vector<Case> cases{{"dam_break_d0.01", "dam_break", kDamBreakLikeForLike},
                          {"dam_break_d0.005", "dam_break", kDamBreakLikeForLike},
                          {"paper_case2_all_terms", "paper_case2", {}}};
  cases[1].sets.push_back("resolution.d0=0.005");
  for (const auto& c : cases) {
    auto s = make(c.scene, c.sets);
    for (int threads : {1, 2}) {
      const std::string suffix = "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(("rhs/" + c.label + suffix).c_str(), bench_rhs, s, threads)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
      for (const std::string m : {"pc", "erk", "cvode"})
        benchmark::RegisterBenchmark(("step_" + m + "/" + c.label + suffix).c_str(), bench_step, s,
                                     threads, m)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
