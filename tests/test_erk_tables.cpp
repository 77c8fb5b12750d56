// Explicit Runge-Kutta tables: the registry, and the stability functions against analytic ones.
#include <gtest/gtest.h>

#include <cmath>

#include "crownsph/integrators/arkode_erk.hpp"
#include "crownsph/integrators/erk_tables.hpp"

using namespace crownsph;

namespace {
constexpr double kPi = 3.14159265358979323846;
double imaginary_limit(const std::string& name) {
  return stability_radius(stability_polynomial(erk_table(name)), kPi / 2);
}
double real_limit(const std::string& name) {
  return stability_radius(stability_polynomial(erk_table(name)), kPi);
}
}  // namespace

TEST(ErkTables, EveryNameLoadsAndIsConsistent) {
  for (const auto& name : erk_table_names()) {
    const ErkTable t = erk_table(name);
    EXPECT_EQ(t.name, name);
    ASSERT_EQ(t.b.size(), static_cast<std::size_t>(t.stages)) << name;
    double sb = 0;
    for (int i = 0; i < t.stages; ++i) {
      double row = 0;
      for (int j = 0; j < t.stages; ++j) {
        row += t.a(i, j);
        if (j >= i) {
          EXPECT_EQ(t.a(i, j), 0.0) << name << " is not explicit";
        }
      }
      EXPECT_NEAR(row, t.c[i], 1e-14) << name << ": row sum " << i;  // c = A 1
      sb += t.b[i];
    }
    EXPECT_NEAR(sb, 1.0, 1e-14) << name;
    // Order p means gamma_k = 1/k! for k <= p (R(z) = e^z + O(z^(p+1))).
    const auto gamma = stability_polynomial(t);
    double fact = 1;
    for (int k = 1; k <= std::min(t.order, static_cast<int>(gamma.size()) - 1); ++k) {
      fact *= k;
      EXPECT_NEAR(gamma[k] * fact, 1.0, 1e-12) << name << ": gamma_" << k;
    }
  }
  EXPECT_EQ(erk_table("ARKODE_DORMAND_PRINCE_7_4_5").name, "DORMAND_PRINCE_7_4_5");
  EXPECT_TRUE(erk_table("DORMAND_PRINCE_7_4_5").fsal());
  EXPECT_TRUE(erk_table("RDPK3SpFSAL35").fsal());
  EXPECT_FALSE(erk_table("RDPK3Sp35").fsal());
}

TEST(ErkTables, UnknownNameListsTheKnownOnes) {
  try {
    erk_table("RK45");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'RK45' is not a known explicit Runge-Kutta table"), std::string::npos) << m;
    EXPECT_NE(m.find("HEUN_EULER_2_1_2, BOGACKI_SHAMPINE_4_2_3"), std::string::npos) << m;
    EXPECT_NE(m.find("RDPK3SpFSAL49"), std::string::npos) << m;
  }
}

TEST(ErkTables, StabilityLimitsMatchTheAnalyticOnes) {
  // Zonneveld 4 shares the classical RK4's R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24:
  // |R(iy)|^2 = 1 - y^6/72 + y^8/576, stable up to y = 2 sqrt(2); on the real axis up to the
  // root of R(-x) = 1, x = 2.785293563... The scan's step is 40/20000 and the bisection then
  // converges to rounding: 1e-9 is well above that.
  EXPECT_NEAR(imaginary_limit("ZONNEVELD_5_3_4"), 2 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(real_limit("ZONNEVELD_5_3_4"), 2.785293563405282, 1e-9);
  // pc, the explicit midpoint rule: R = 1 + z + z^2/2, |R(iy)|^2 = 1 + y^4/4 > 1 for every y > 0
  // (only the 1e-12 slack, y < 2e-3, passes), and R(-2) = 1.
  const auto pc = stability_polynomial(pc_table());
  ASSERT_EQ(pc.size(), 3u);
  EXPECT_LT(stability_radius(pc, kPi / 2), 3e-3);
  EXPECT_NEAR(stability_radius(pc, kPi), 2.0, 1e-9);
  // The RDPK3Sp methods' design: imaginary-axis limits 2.74 (35) and 5.03 (49), real-axis 4.93
  // and 9.47 (../shared/rk_tables/README.md, computed there from the same coefficients; given to
  // 2 decimals, so 0.006).
  for (const char* m : {"RDPK3Sp35", "RDPK3SpFSAL35"}) {
    EXPECT_NEAR(imaginary_limit(m), 2.74, 0.006) << m;
    EXPECT_NEAR(real_limit(m), 4.93, 0.006) << m;
  }
  for (const char* m : {"RDPK3Sp49", "RDPK3SpFSAL49"}) {
    EXPECT_NEAR(imaginary_limit(m), 5.03, 0.006) << m;
    EXPECT_NEAR(real_limit(m), 9.47, 0.006) << m;
  }
  // crownsph's SPH_IMAG2_16, designed for |R| <= 1 on [-13.9965i, 13.9965i] (0.875 per stage;
  // the bound for 16 stages is 15), on [-0.2, 0] and the rays y(-0.02 + i)
  // (scripts/design_imaginary_table.py, checked there on 200 000 points of the axis). The strict
  // radius may only pass Y where |R| is still <= 1 beyond it: 0.1 % is the scan's resolution.
  EXPECT_GE(imaginary_limit("SPH_IMAG2_16"), 13.9965 * 0.999);
  EXPECT_LT(imaginary_limit("SPH_IMAG2_16"), 15.0);  // no 16-stage method passes s - 1
  EXPECT_GE(real_limit("SPH_IMAG2_16"), 0.2);
  EXPECT_GE(
      stability_radius(stability_polynomial(erk_table("SPH_IMAG2_16")), std::atan2(1.0, -0.02)),
      13.9965 * std::hypot(1.0, 0.02) * 0.999);
  // SPH_DAMPED2_11: |R| <= 1 on the rays y(-0.003 + i) up to Y = 9.9456 and on [-2.5, 0], but not
  // on the imaginary axis, where it exceeds 1 (up to 1.169) short of Y: a table for damped
  // acoustic modes only.
  const auto damped = stability_polynomial(erk_table("SPH_DAMPED2_11"));
  EXPECT_GE(stability_radius(damped, std::atan2(1.0, -0.003)), 9.9456 * 0.999);
  EXPECT_GE(real_limit("SPH_DAMPED2_11"), 2.5);
  EXPECT_LT(imaginary_limit("SPH_DAMPED2_11"), 9.0);
}

TEST(ErkTables, EveryTableReachesItsOrderOnASmoothProblem) {
  // y' = -2 t y^2, y(0) = 1: y = 1/(1 + t^2), nonlinear and non-autonomous, so every order
  // condition (and the nodes c) counts; smooth, unlike SPH's spline kernel. Stepped by ERKStep with
  // the table at n and 2n fixed steps to t = 1. n is chosen per order so that the pair sits in
  // the asymptotic range and above rounding (~1e-15): RDPK3Sp49's error changes sign near 16
  // steps, and it reads 2.2 at (8, 16), 3.4 at (16, 32), 3.91 at (64, 128), 3.95 at (128, 256).
  for (const auto& name : erk_table_names()) {
    const ErkTable t = erk_table(name);
    const auto error = [&](int n) {
      OdeProblem pb;
      pb.size = 1;
      pb.rhs = [](double time, const double* y, double* yd) { yd[0] = -2 * time * y[0] * y[0]; };
      pb.stable_dt = [] { return 1.0; };
      pb.scale = {1.0};
      ErkOptions o;
      o.table = name;
      o.dt_fixed = 1.0 / n;
      const double y0 = 1.0;
      ArkodeErk e(pb, &y0, 0.0, o);
      e.advance_to(1.0);
      return std::abs(e.state()[0] - 0.5);
    };
    const int n = t.order >= 7 ? 4 : t.order >= 5 ? 16 : 64;
    const double p = std::log2(error(n) / error(2 * n));
    // Within 0.15 of the design order (measured: every table within 0.1 of it, Fehlberg 6(4)5
    // at +0.26, Fehlberg 7(8) at 4 and 8 steps 7.54, bound 7: more steps reach rounding).
    EXPECT_GT(p, t.order == 8 ? 7.0 : t.order - 0.15) << name << ": observed " << p;
    std::printf("%-24s order %d, observed %.2f\n", name.c_str(), t.order, p);
  }
}
