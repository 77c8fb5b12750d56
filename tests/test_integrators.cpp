// Integrators behind one interface: convergence orders, tolerances, agreement, step hooks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <ostream>
#include <random>

#include "crownsph/integrators/arkode_erk.hpp"
#include "crownsph/integrators/cvode_adams.hpp"
#include "crownsph/integrators/predictor_corrector.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/rhs/semidiscretisation.hpp"
#include "crownsph/run/simulation.hpp"

using namespace crownsph;

namespace {

// The elliptical drop, coarse (d0 = 0.2: 80 particles), no MLS: a smooth problem whose
// right-hand side changes only through the positions in the kernel.
struct Drop {
  Scene scene;
  Layout layout;
  std::unique_ptr<RightHandSide> f;
  std::vector<double> y0;
  explicit Drop(std::vector<std::string> sets = {}) {
    sets.insert(sets.begin(), {"resolution.d0=0.2", "physics.mls=false"});
    scene = load_scene(std::string(CROWNSPH_SOURCE_DIR) + "/cases/elliptical_drop.toml", sets);
    layout = make_layout(scene);
    f = std::make_unique<RightHandSide>(scene, layout);
    y0.resize(f->state_size());
    pack_initial_state(layout.fluid, y0.data());
  }
  OdeProblem problem(std::function<bool(double, double*, long)> hook = {}) {
    OdeProblem pb = semidiscretisation(scene, layout, *f);  // U = 100 m/s, rho0 = 1000
    pb.after_step = std::move(hook);
    return pb;
  }
};

constexpr double kT = 5e-4;  // [s]: particles move ~d0/4, a few pairs cross kernel breakpoints

// Max over positions of |y - ref| / d0.
double position_error(const double* y, const std::vector<double>& ref, std::size_t n, double d0) {
  double e = 0;
  for (std::size_t k = 0; k < 2 * n; ++k) e = std::max(e, std::abs(y[k] - ref[k]) / d0);
  return e;
}

std::vector<double> reference(Drop& d) {
  // Verner 6(5) at 2000 fixed steps: its error (< 1e-13 d0) is far below every error measured.
  ErkOptions o;
  o.table = "VERNER_8_5_6";
  o.dt_fixed = kT / 2000;
  ArkodeErk ref(d.problem(), d.y0.data(), 0.0, o);
  ref.advance_to(kT);
  return {ref.state(), ref.state() + d.y0.size()};
}

// `fine`, when given, receives the error at the finer step.
double observed_order(const std::function<std::unique_ptr<Integrator>(double dt)>& make, Drop& d,
                      const std::vector<double>& ref, int n_coarse, double* fine = nullptr) {
  double e[2];
  for (int k = 0; k < 2; ++k) {
    auto in = make(kT / (n_coarse << k));
    in->advance_to(kT);
    e[k] = position_error(in->state(), ref, d.layout.fluid.size(), d.scene.d0);
  }
  std::printf("  errors %.3e %.3e\n", e[0], e[1]);
  if (fine) *fine = e[1];
  return std::log2(e[0] / e[1]);
}

// Advances to `t_end` through the MLS times k dmls as a run does (Simulation::run): stop there,
// re-initialise the density (10), restart.
void advance_with_mls(Integrator& in, RightHandSide& f, double t_end, double dmls) {
  std::vector<double> y;
  for (const Stop& s : stop_schedule({t_end}, dmls, in.time())) {
    in.advance_to(s.t);
    if (!s.mls) continue;
    y.assign(in.state(), in.state() + f.state_size());
    f.reinitialise_density(y.data());
    in.restart(y.data());
  }
}

// The same orders with the full model's MLS at fixed times (issue 17): with MLS every K
// steps the model changed with the step and no method converged (docs/integrators.md). The
// MLS interval is a multiple of every step, as the issue asks.
double observed_order_with_mls(
    const std::function<std::unique_ptr<Integrator>(Drop&, double dt)>& make, int n_coarse) {
  Drop d({"physics.mls=true"});
  const double dmls = kT / std::min(4, n_coarse);
  ErkOptions o;
  o.table = "VERNER_8_5_6";
  o.dt_fixed = kT / 2000;  // 500 steps per MLS interval
  ArkodeErk ref(d.problem(), d.y0.data(), 0.0, o);
  advance_with_mls(ref, *d.f, kT, dmls);
  const std::vector<double> r(ref.state(), ref.state() + d.y0.size());
  double e[2];
  for (int k = 0; k < 2; ++k) {
    auto in = make(d, kT / (n_coarse << k));
    advance_with_mls(*in, *d.f, kT, dmls);
    e[k] = position_error(in->state(), r, d.layout.fluid.size(), d.scene.d0);
  }
  std::printf("  errors with MLS at fixed times %.3e %.3e\n", e[0], e[1]);
  return std::log2(e[0] / e[1]);
}

}  // namespace

TEST(Integrators, PredictorCorrectorIsSecondOrderWithMlsAtFixedTimes) {
  const double p = observed_order_with_mls(
      [](Drop& d, double dt) {
        return std::make_unique<PredictorCorrector>(d.problem(), d.y0.data(), 0.0, dt);
      },
      8);
  EXPECT_NEAR(p, 2.0, 0.2);
}

namespace {
// pc's observed order on the drop with `sets`, at 8 and 16 fixed steps.
double pc_order(const std::vector<std::string>& sets) {
  Drop d(sets);
  const auto ref = reference(d);
  return observed_order(
      [&](double dt) {
        return std::make_unique<PredictorCorrector>(d.problem(), d.y0.data(), 0.0, dt);
      },
      d, ref, 8);
}
}  // namespace

// delta-SPH is continuous in the state: the model stays an ODE and pc keeps its order. Antuono's
// form: molteni's sum plus the renormalised gradients, and molteni's alone at the free surface,
// where the renormalisation fails (measured 1.85: errors 7.75e-5, 2.15e-5).
TEST(Integrators, PredictorCorrectorIsSecondOrderWithDensityDiffusion) {
  EXPECT_NEAR(pc_order({"physics.density_diffusion=antuono"}), 2.0, 0.2);
}

// Particle shifting (issue 46) is a transport velocity in f: measured 1.97 (errors 1.1e-4, 2.9e-5).
TEST(Integrators, PredictorCorrectorIsSecondOrderWithShifting) {
  EXPECT_NEAR(pc_order({"physics.shifting=delta_plus", "physics.xsph=false"}), 2.0, 0.2);
}

TEST(Integrators, PredictorCorrectorIsSecondOrder) {
  EXPECT_NEAR(pc_order({}), 2.0, 0.2);
}

// The drop turned about its axis (issue 48): a spheroid with u_r = -50 r, u_z = 100 z, whose
// cylindrical divergence is 0. The hoop terms are smooth in the state away from r = d0/4 (the
// axis's floor, which no particle nears here): the model stays an ODE.
const std::vector<std::string> kAxisymmetricDrop{
    "domain.geometry=axisymmetric", "domain.x_min=0.0",
    "drop.velocity_gradient=[[-50.0, 0.0], [0.0, 100.0]]"};

TEST(Integrators, PredictorCorrectorIsSecondOrderAxisymmetric) {
  EXPECT_NEAR(pc_order(kAxisymmetricDrop), 2.0, 0.2);
}

struct TableCase {
  const char* name;
  int order;
  int n = 8;      // coarse step count: the pair (n, 2n) must sit between the asymptotic regime and
                  // the reference's error floor (~1e-13 d0)
  int n_mls = 0;  // the same with MLS at fixed times, where it differs (0: n)
  double bound = 0;  // the observed order must exceed this (0: within 0.3 of the design order)
};

// How gtest and ctest -N show a case: by its table's name, not its bytes.
void PrintTo(const TableCase& tc, std::ostream* os) {
  *os << tc.name;
}

class ErkOrder : public ::testing::TestWithParam<TableCase> {};

// Within 0.3 of the design order, unless a case names its bound. Fehlberg 7(8) reaches the
// reference's 1e-13 floor after 8 steps, so it is measured at 2 and 4 steps, still short of its
// asymptote: 7.2, bound 7. The RDPK3Sp 4(3) methods, which reach order 3.91 on a smooth problem
// (ErkTables.EveryTableReachesItsOrderOnASmoothProblem), read 3.77 on the drop at (8, 16) steps,
// 3.68 with MLS at fixed times, and less with finer steps (3.57 at (32, 64)): the cubic spline
// is only twice differentiable at its breakpoints, and these methods' error constants, tuned
// for stability, make that show earlier than in the other fourth-order tables. Bound 3.6.
double order_bound(const TableCase& tc) {
  return tc.bound > 0 ? tc.bound : tc.order - 0.3;
}

namespace {
// The observed order of table tc at fixed steps n and 2n on the drop with `sets`.
double erk_order(const TableCase& tc, const std::vector<std::string>& sets, int n,
                 double* fine = nullptr) {
  Drop d(sets);
  const auto ref = reference(d);
  ErkOptions o;
  o.table = tc.name;
  return observed_order(
      [&](double dt) {
        o.dt_fixed = dt;
        return std::make_unique<ArkodeErk>(d.problem(), d.y0.data(), 0.0, o);
      },
      d, ref, n, fine);
}
}  // namespace

TEST_P(ErkOrder, FixedStepConvergesAtDesignOrder) {
  const auto tc = GetParam();
  const double p = erk_order(tc, {}, tc.n);
  std::printf("%s: observed order %.2f (design %d)\n", tc.name, p, tc.order);
  EXPECT_GT(p, order_bound(tc));
}

// Every table meets its bound on the axisymmetric drop, as in the plane, except Fehlberg 7(8),
// which reads 6.55 at 3 and 6 steps (errors 2.6e-10, 2.7e-12) and 6.63 at 2 and 4, as with
// delta-SPH (6.64): the cubic spline is only twice differentiable at its breakpoints, which an
// eighth-order method sees first (the bounds' comment above). Its bound here is 6.5.
TEST_P(ErkOrder, FixedStepConvergesAtDesignOrderAxisymmetric) {
  const auto tc = GetParam();
  const double p = erk_order(tc, kAxisymmetricDrop, tc.order == 8 ? 3 : tc.n);
  std::printf("%s, axisymmetric: observed order %.2f (design %d)\n", tc.name, p, tc.order);
  EXPECT_GT(p, tc.order == 8 ? 6.5 : order_bound(tc));
}

TEST_P(ErkOrder, FixedStepConvergesAtDesignOrderWithMlsAtFixedTimes) {
  const auto tc = GetParam();
  ErkOptions o;
  o.table = tc.name;
  const double p = observed_order_with_mls(
      [&](Drop& d, double dt) {
        o.dt_fixed = dt;
        return std::make_unique<ArkodeErk>(d.problem(), d.y0.data(), 0.0, o);
      },
      tc.n_mls > 0 ? tc.n_mls : tc.n);
  std::printf("%s with MLS at fixed times: observed order %.2f (design %d)\n", tc.name, p,
              tc.order);
  // As without MLS (above). Zonneveld 5(3)4 reads 3.66 at (8, 16) steps, still short of its
  // asymptote (3.79 there without MLS): measured at (16, 32).
  EXPECT_GT(p, order_bound(tc));
}

// delta-SPH keeps the model an ODE: every table keeps its order. Molteni's form, which is smooth
// in the state. Antuono's switches to molteni's sum where a particle's renormalisation matrix
// crosses the conditioning threshold, a jump in f: every table still meets its bound with it
// except Fehlberg 7(8), which reads 6.64 (measured; docs/integrators.md). Fehlberg 7(8) is
// measured at 3 and 6 steps (errors 2.4e-10, 1.8e-12, above the reference's ~1e-13 floor).
TEST_P(ErkOrder, FixedStepConvergesAtDesignOrderWithDensityDiffusion) {
  const auto tc = GetParam();
  const double p = erk_order(tc, {"physics.density_diffusion=molteni"}, tc.order == 8 ? 3 : tc.n);
  std::printf("%s with delta-SPH: observed order %.2f (design %d)\n", tc.name, p, tc.order);
  EXPECT_GT(p, order_bound(tc));  // as without it (above)
}

// Particle shifting is a transport velocity inside f (issue 46): the model stays an ODE. On the
// drop, whose 80 particles all lie in the free-surface zones, pc and every table of order 3
// keep their order. Above it the errors stop at a floor of 1e-9 to 5e-8 d0 (the cubic spline's
// gradient is only C1, and the shift, c/10 = 140 m/s here, moves pairs across its kink at
// r = h faster than the flow): measured, the same with a reference of 8000 steps. The bound
// therefore reads: the design order's bound, or a finer error below 5e-8 d0. Before the
// projection faded with the eigenvalue gap (a normal that turns fast at near-equal eigenvalues)
// the errors were 1e-3 d0 and no table converged.
TEST_P(ErkOrder, FixedStepConvergesAtDesignOrderWithShifting) {
  const auto tc = GetParam();
  double fine = 0;
  const double p = erk_order(tc, {"physics.shifting=delta_plus", "physics.xsph=false"},
                             tc.order == 8 ? 3 : tc.n, &fine);
  std::printf("%s with shifting: observed order %.2f (design %d)\n", tc.name, p, tc.order);
  EXPECT_TRUE(p > order_bound(tc) || fine < 5e-8) << "order " << p << ", error " << fine;
}

INSTANTIATE_TEST_SUITE_P(
    Tables, ErkOrder,
    ::testing::Values(TableCase{"HEUN_EULER_2_1_2", 2}, TableCase{"BOGACKI_SHAMPINE_4_2_3", 3},
                      TableCase{"ARK324L2SA_ERK_4_2_3", 3}, TableCase{"ZONNEVELD_5_3_4", 4, 8, 16},
                      TableCase{"ARK436L2SA_ERK_6_3_4", 4}, TableCase{"SAYFY_ABURUB_6_3_4", 4, 16},
                      TableCase{"ARK437L2SA_ERK_7_3_4", 4}, TableCase{"CASH_KARP_6_4_5", 5},
                      TableCase{"FEHLBERG_6_4_5", 5}, TableCase{"DORMAND_PRINCE_7_4_5", 5},
                      TableCase{"ARK548L2SA_ERK_8_4_5", 5}, TableCase{"VERNER_8_5_6", 6},
                      TableCase{"FEHLBERG_13_7_8", 8, 2, 0, 7.0}, TableCase{"KNOTH_WOLKE_3_3", 3},
                      TableCase{"RDPK3Sp35", 3}, TableCase{"RDPK3SpFSAL35", 3},
                      TableCase{"RDPK3Sp49", 4, 8, 0, 3.6},
                      TableCase{"RDPK3SpFSAL49", 4, 8, 0, 3.6}, TableCase{"SPH_IMAG2_16", 2},
                      TableCase{"SPH_DAMPED2_11", 2}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Integrators, Sundials311WorkaroundRestoresTheOrder) {
  // Tables whose last node is 1 but whose last stage is not the solution: stepped without a
  // post-processing function, ARKODE 6.4.1 reuses that stage as f(y_{n+1}) (one evaluation per
  // step too few) and ARK324 drops from order 3 to ~2, Verner 6(5) from 6 to ~3. crownsph sets
  // a post-processing function for them and gets the design order back.
  Drop d;
  const auto ref = reference(d);
  EXPECT_TRUE(erk_table_needs_fresh_evaluation("HEUN_EULER_2_1_2"));
  EXPECT_FALSE(erk_table_needs_fresh_evaluation("DORMAND_PRINCE_7_4_5"));  // truly FSAL
  EXPECT_FALSE(erk_table_needs_fresh_evaluation("BOGACKI_SHAMPINE_4_2_3"));
  EXPECT_FALSE(erk_table_needs_fresh_evaluation("CASH_KARP_6_4_5"));  // last node < 1
  for (const TableCase tc : {TableCase{"ARK324L2SA_ERK_4_2_3", 3}, TableCase{"VERNER_8_5_6", 6}}) {
    ASSERT_TRUE(erk_table_needs_fresh_evaluation(tc.name));
    double p[2];
    for (int fix = 0; fix < 2; ++fix) {
      ErkOptions o;
      o.table = tc.name;
      o.reset_mode = true;  // the mode that would leave the post-processing function unset
      o.sundials_311_workaround = fix == 1;
      p[fix] = observed_order(
          [&](double dt) {
            o.dt_fixed = dt;
            return std::make_unique<ArkodeErk>(d.problem(), d.y0.data(), 0.0, o);
          },
          d, ref, 8);
    }
    std::printf("%s order without / with the workaround: %.2f / %.2f\n", tc.name, p[0], p[1]);
    EXPECT_LT(p[0], tc.order - 0.8);
    EXPECT_GT(p[1], tc.order - 0.3);
  }
  // Heun-Euler keeps order 2 either way, but the defect shows in the evaluation count.
  for (int fix = 0; fix < 2; ++fix) {
    ErkOptions o;
    o.table = "HEUN_EULER_2_1_2";
    o.reset_mode = true;
    o.sundials_311_workaround = fix == 1;
    o.dt_fixed = kT / 10;
    ArkodeErk e(d.problem(), d.y0.data(), 0.0, o);
    e.advance_to(kT);
    EXPECT_EQ(e.stats().rhs_evals, (fix ? 2 : 1) * e.stats().steps + 1) << "workaround " << fix;
  }
}

TEST(Integrators, AdaptiveRunsMeetTheirTolerance) {
  Drop d;
  const auto ref = reference(d);
  const std::size_t n = d.layout.fluid.size();
  for (double rtol : {1e-6, 1e-8}) {
    ErkOptions o;
    o.rtol = rtol;
    o.stability_limit = false;  // error control alone sets the step here
    ArkodeErk erk(d.problem(), d.y0.data(), 0.0, o);
    erk.advance_to(kT);
    CvodeOptions c;
    c.rtol = rtol;
    CvodeAdams cv(d.problem(), d.y0.data(), 0.0, c);
    cv.advance_to(kT);
    const double e_erk = position_error(erk.state(), ref, n, d.scene.d0);
    const double e_cv = position_error(cv.state(), ref, n, d.scene.d0);
    std::printf(
        "rtol %.0e: Dormand-Prince error %.2e d0 (%ld steps), CVODE Adams %.2e d0 (%ld steps)\n",
        rtol, e_erk, erk.stats().steps, e_cv, cv.stats().steps);
    // Local error control: the global error in units of the tolerance scale (d0) stays within
    // a small multiple of rtol over these ~20-200 steps. 10x is the customary allowance.
    EXPECT_LT(e_erk, 10 * rtol);
    EXPECT_LT(e_cv, 10 * rtol);
    EXPECT_GT(erk.stats().steps, 0);
  }
}

// integrator.cfl above 1 caps each adaptive ERK step at that Courant number (ARKODE takes a
// CFL fraction below 1 only; issue 19: a table's limit lies at C = 2-12). At rtol 1e-2 error
// control alone takes steps of C = 3.7 on the drop (d0 = 0.1), so the cap is what bounds them.
TEST(Integrators, StabilityLimitAboveOneCapsTheStep) {
  ErkOptions o;
  o.table = "RDPK3SpFSAL35";
  o.rtol = 1e-2;
  o.stability_limit = false;
  Drop free_drop({"resolution.d0=0.1"});
  ArkodeErk free_run(free_drop.problem(), free_drop.y0.data(), 0.0, o);
  free_run.advance_to(kT);
  Drop d({"resolution.d0=0.1", "integrator.cfl=1.5"});
  OdeProblem pb = d.problem();
  const double cap = pb.stable_dt();  // at t = 0; the drop's bound drifts < 1 % over kT
  o.stability_limit = true;
  ArkodeErk capped(std::move(pb), d.y0.data(), 0.0, o);
  capped.advance_to(kT);
  std::printf(
      "free: dt_max %.3e s; capped: dt_max %.3e s, bound at C = 1.5 %.3e s, %ld of %ld steps "
      "limited\n",
      free_run.stats().dt_max, capped.stats().dt_max, cap, capped.stats().stability_limited_steps,
      capped.stats().steps);
  EXPECT_GT(free_run.stats().dt_max, 1.2 * cap);
  EXPECT_LE(capped.stats().dt_max, 1.01 * cap);
  EXPECT_GT(capped.stats().dt_max, 0.9 * cap);  // the cap sits at C = 1.5, not at C < 1
  EXPECT_GT(capped.stats().stability_limited_steps, 0);
}

TEST(Integrators, AllMethodsAgreeOnTheSameState) {
  Drop d;
  const auto ref = reference(d);
  const std::size_t n = d.layout.fluid.size();
  PredictorCorrector pc(d.problem(), d.y0.data(), 0.0, kT / 400);
  pc.advance_to(kT);
  ErkOptions o;
  o.rtol = 1e-9;
  ArkodeErk erk(d.problem(), d.y0.data(), 0.0, o);
  erk.advance_to(kT);
  CvodeOptions c;
  c.rtol = 1e-9;
  CvodeAdams cv(d.problem(), d.y0.data(), 0.0, c);
  cv.advance_to(kT);
  // pc at dt = 1.25e-6 s: second-order error ~ (dt c/h)^2 * displacement ~ 1e-6 d0.
  EXPECT_LT(position_error(pc.state(), ref, n, d.scene.d0), 1e-5);
  EXPECT_LT(position_error(erk.state(), ref, n, d.scene.d0), 1e-7);
  EXPECT_LT(position_error(cv.state(), ref, n, d.scene.d0), 1e-7);
}

TEST(Integrators, StepHookFiresOnEveryAcceptedStep) {
  // The hook sees steps 1, 2, 3, ... exactly once each; editing the state every K = 3 steps
  // (as MLS does) restarts CVODE and resets ERKStep in reset mode, and does not break the count.
  for (const std::string method : {"pc", "erk-hook", "erk-reset", "cvode"}) {
    Drop d;
    std::vector<long> seen;
    long edits = 0;
    auto hook = [&](double, double* y, long step) {
      seen.push_back(step);
      if (step % 3 != 0) return false;
      y[4 * d.layout.fluid.size()] += 1e-9;  // a tiny edit, as a re-initialisation would make
      ++edits;
      return true;
    };
    std::unique_ptr<Integrator> in;
    ErkOptions o;
    o.rtol = 1e-6;
    o.reset_mode = method == "erk-reset";
    if (method == "pc")
      in = std::make_unique<PredictorCorrector>(d.problem(hook), d.y0.data(), 0.0, kT / 20);
    else if (method == "cvode")
      in = std::make_unique<CvodeAdams>(d.problem(hook), d.y0.data(), 0.0, CvodeOptions{});
    else
      in = std::make_unique<ArkodeErk>(d.problem(hook), d.y0.data(), 0.0, o);
    in->advance_to(kT / 2);
    in->advance_to(kT);
    std::printf("%s: %ld steps, %zu hook calls, %ld edits\n", method.c_str(), in->stats().steps,
                seen.size(), edits);
    ASSERT_EQ(static_cast<long>(seen.size()), in->stats().steps) << method;
    for (std::size_t k = 0; k < seen.size(); ++k)
      EXPECT_EQ(seen[k], static_cast<long>(k + 1)) << method;
    EXPECT_EQ(edits, in->stats().steps / 3) << method;
    EXPECT_DOUBLE_EQ(in->time(), kT) << method;
  }
}

// The stops of a run with MLS at fixed times: merged with the output times where they meet,
// even an ulp apart (3 x 0.1 is 0.30000000000000004), never a stop at the end for MLS alone,
// and a resume from a frame at an MLS time applies that MLS first.
TEST(Integrators, StopScheduleMergesOutputAndMlsTimes) {
  const auto stops = stop_schedule({0.3, 0.6}, 0.1, 0.0);
  ASSERT_EQ(stops.size(), 6u);
  const double t[] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const bool out[] = {false, false, true, false, false, true};
  const bool mls[] = {true, true, true, true, true, false};
  for (std::size_t k = 0; k < stops.size(); ++k) {
    EXPECT_NEAR(stops[k].t, t[k], 1e-15) << k;
    EXPECT_EQ(stops[k].output, out[k]) << k;
    EXPECT_EQ(stops[k].mls, mls[k]) << k;
  }
  EXPECT_EQ(stops[2].t, 0.3);  // the user's output time, not 3 x 0.1
  const auto resumed = stop_schedule({0.3, 0.6}, 0.1, 0.3);
  ASSERT_EQ(resumed.size(), 4u);
  EXPECT_EQ(resumed[0].t, 0.3);
  EXPECT_TRUE(resumed[0].mls);
  EXPECT_FALSE(resumed[0].output);
  EXPECT_TRUE(stop_schedule({0.3}, 0.0, 0.0)[0].output);  // no MLS: the outputs alone
}

// The error tests' WRMS norm (sun::Vector) depends only on the values, not on their order, so
// that a run over processes, which sums each process's part and then the parts, takes the steps
// of one process: a shuffled vector gives the same bits. The straightforward sum in index order
// differs from it within that sum's own bound of rounding, n eps relative.
TEST(Integrators, TheNormDependsOnlyOnTheValues) {
  sun::Context ctx;
  const std::size_t n = 10007;
  sun::Vector x(n, ctx), w(n, ctx), xs(n, ctx), ws(n, ctx);
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> mag(0.0, 3.0);  // values over many decades
  for (std::size_t i = 0; i < n; ++i) {
    x.data()[i] = (i % 2 ? -1.0 : 1.0) * mag(rng);
    w.data()[i] = mag(rng);
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  double naive = 0;
  for (std::size_t i = 0; i < n; ++i) {
    xs.data()[i] = x.data()[order[i]];
    ws.data()[i] = w.data()[order[i]];
    const double t = x.data()[i] * w.data()[i];
    naive += t * t;
  }
  naive = std::sqrt(naive / static_cast<double>(n));
  const double a = N_VWrmsNorm(x.get(), w.get()), b = N_VWrmsNorm(xs.get(), ws.get());
  EXPECT_EQ(a, b);  // the same bits
  EXPECT_NEAR(a, naive, static_cast<double>(n) * 1.2e-16 * naive);
  N_Vector c = N_VClone(x.get());  // the integrators' clones use it too
  N_VScale(1.0, x.get(), c);
  EXPECT_EQ(N_VWrmsNorm(c, w.get()), a);
  N_VDestroy(c);
  x.data()[3] = std::nan("");
  EXPECT_TRUE(std::isnan(N_VWrmsNorm(x.get(), w.get())));  // a failed step stays failed
}
