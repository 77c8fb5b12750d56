// Explicit Runge-Kutta tables by name, their stability functions, and their ARKODE handles.
#include "crownsph/integrators/erk_tables.hpp"

#include <arkode/arkode_butcher_erk.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crownsph {

namespace {

// ARKODE 6.4's explicit tables (arkode_butcher_erk.h), in its order.
const char* const kArkodeTables[] = {
    "HEUN_EULER_2_1_2",     "BOGACKI_SHAMPINE_4_2_3", "ARK324L2SA_ERK_4_2_3", "ZONNEVELD_5_3_4",
    "ARK436L2SA_ERK_6_3_4", "SAYFY_ABURUB_6_3_4",     "CASH_KARP_6_4_5",      "FEHLBERG_6_4_5",
    "DORMAND_PRINCE_7_4_5", "ARK548L2SA_ERK_8_4_5",   "VERNER_8_5_6",         "FEHLBERG_13_7_8",
    "KNOTH_WOLKE_3_3",      "ARK437L2SA_ERK_7_3_4",   "ARK548L2SAb_ERK_8_4_5"};

struct OwnTable {
  const char* name;
  int order, embedded_order;
  std::vector<double> b, c, d;
  std::vector<std::vector<double>> A;
};

// Ranocha, Dalcin, Parsani & Ketcheson (2022), Commun. Appl. Math. Comput. 4, 1191-1228
// (arXiv:2104.06836), coefficients as published in OrdinaryDiffEq.jl
// (lib/OrdinaryDiffEqLowStorageRK/src/low_storage_rk_caches.jl), expanded from their 3S*+
// low-storage registers into Butcher form (docs/integrators.md, "Tables made for SPH"). The FSAL
// methods carry their error estimate's extra stage f(y_{n+1}) as a last stage with A's row = b
// and node 1, which ERKStep reuses as the next step's first stage. d = b - b_hat, where b_hat
// weights the published error estimate.
const OwnTable kOwnTables[] = {
    {"RDPK3Sp35",
     3,
     2,
     {0.11479315633699005, 0.0893355929523286, 0.4355858717379232, 0.24735852952572862,
      0.11292684944702953},
     {0.0, 0.23002850628781543, 0.4050049049262915, 0.8947823877926759, 0.7235108137218887},
     {0.12494997553857075, 0.0834668701550896, 0.4229270789189795, 0.24981402950532622,
      0.11884204588203388},
     {{0.0, 0.0, 0.0, 0.0, 0.0},
      {0.23002850628781543, 0.0, 0.0, 0.0, 0.0},
      {0.10285911568087451, 0.30214578924541696, 0.0, 0.0, 0.0},
      {0.06278864320165552, 0.029433640643750064, 0.8025601039472704, 0.0, 0.0},
      {0.047715253595002234, 0.03637074200322919, 0.20320891835989438, 0.43621589976376296, 0.0}}},
    {"RDPK3SpFSAL35",
     3,
     2,
     {0.11479359710235412, 0.08933442853113313, 0.43558710250086163, 0.2473576188201451,
      0.11292725304550591, 0.0},
     {0.0, 0.23002986245180762, 0.40500460720949905, 0.8947822893693433, 0.7235136928826589, 1.0},
     {0.13474552715435123, 0.0060317231192309195, 0.4713498860932862, 0.32291355688227236,
      0.16703536186945442, -0.10207605511859524},
     {{0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.23002986245180762, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.1028611905146702, 0.30214341669482886, 0.0, 0.0, 0.0, 0.0},
      {0.06278872625842052, 0.029432944569291734, 0.8025606185416311, 0.0, 0.0, 0.0},
      {0.047715578851412185, 0.03637030463243372, 0.20321191503846886, 0.4362158943603441, 0.0,
       0.0},
      {0.11479359710235412, 0.08933442853113313, 0.43558710250086163, 0.2473576188201451,
       0.11292725304550591, 0.0}}},
    {"RDPK3Sp49",
     4,
     3,
     {0.04503731969165885, 0.1859217322011969, 0.0332972750920763, -0.004784222621050199,
      0.004055848062637568, 0.4185027999682794, -0.004381894507474278, 0.027128460973244423,
      0.295222681139431},
     {0.0, 0.28363435319778263, 0.5484073767552486, 0.3687229456675708, -0.6806119916032094,
      0.3518526451892057, 1.6659419202046721, 0.9715276989307337, 0.9051569554420044},
     {0.044568080103608236, 0.2542466333531299, 0.030011976879000472, -0.004256889407744768,
      0.0029334461125620085, 0.34154169772469056, -0.0027644858822106896, -0.03979401239919432,
      0.3735135535161585},
     {{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.28363435319778263, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {-0.4252424211094479, 0.9736497978646965, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.3494710962095328, -0.318984007179724, 0.338235856637762, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {-1.1454565470502835, 1.974063223616099, -1.15072488614724, -0.35849378202178506, 0.0, 0.0,
       0.0, 0.0, 0.0},
      {0.11056933109233356, 0.13816559445774368, 0.09617580031617712, 0.011055875137676481,
       -0.0041139558147251344, 0.0, 0.0, 0.0, 0.0},
      {-0.005576664620223659, 0.2688173331232305, -0.01735312284108856, -0.020314566957107198,
       0.012399979303842049, 1.427968962196019, 0.0, 0.0, 0.0},
      {0.059922985040436194, 0.2550398488644096, 0.0439550400316371, -0.006914790423822006,
       0.005735363107480835, 0.5957045751902045, 0.01808467712038743, 0.0, 0.0},
      {0.050481291526817546, 0.20675212765680492, 0.037396641284638654, -0.0052448043942128885,
       0.00447345844551341, 0.46075791568277247, -0.010036806439781769, 0.1605771316794521, 0.0}}},
    {"RDPK3SpFSAL49",
     4,
     3,
     {0.04503732627263747, 0.18592173036998483, 0.03329729672569718, -0.004784204180958978,
      0.004055835961031312, 0.4185027772596075, -0.004381901968919326, 0.0271284379644609,
      0.2952227015964592, 0.0},
     {0.0, 0.2836343005184365, 0.5484076570002892, 0.3687228761669439, -0.6806126440140852,
      0.3518526124230705, 1.6659419948795935, 0.9715279295934716, 0.9051569840159591, 1.0},
     {0.0652378934207591, 0.18521068328375925, 0.00988378549202451, -0.006120712922768666,
      0.004509426865545986, 0.38244849230470607, -0.008520337408895892, -0.012170677682113704,
      0.4290756952405679, -0.049554248593584385},
     {{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.2836343005184365, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {-0.425242353465185, 0.9736500104654742, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.3494710458958477, -0.3189840922531554, 0.33823592252425155, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
       0.0},
      {-1.145460146662377, 1.9740707774514532, -1.150728913692543, -0.35849436111061833, 0.0, 0.0,
       0.0, 0.0, 0.0, 0.0},
      {0.11056927920649595, 0.13816563826520348, 0.09617578616276437, 0.011055852857078202,
       -0.004113944068471528, 0.0, 0.0, 0.0, 0.0, 0.0},
      {-0.005576592812998327, 0.26881731328705216, -0.01735305546113461, -0.020314507097241006,
       0.01239994291532874, 1.4279688940485864, 0.0, 0.0, 0.0, 0.0},
      {0.05992300798168951, 0.2550398960928815, 0.04395507975525484, -0.006914765525303225,
       0.005735347094610087, 0.5957046547103957, 0.01808470948394314, 0.0, 0.0, 0.0},
      {0.05048130569255467, 0.20675215483652518, 0.037396670487613554, -0.005244784796996849,
       0.004473445716314635, 0.4607579544946857, -0.010036827009418117, 0.1605770645946802, 0.0,
       0.0},
      {0.04503732627263747, 0.18592173036998483, 0.03329729672569718, -0.004784204180958978,
       0.004055835961031312, 0.4185027772596075, -0.004381901968919326, 0.0271284379644609,
       0.2952227015964592, 0.0}}},
};

// crownsph's own second-order tables for spectra next to the imaginary axis
// (docs/integrators.md, "Tables made for SPH"), designed by scripts/design_imaginary_table.py
// (its defaults): |R(z)| <= 1 on [-iY, iY] with Y = 13.9965 (0.8748 per stage;
// 15 is the bound for 16 stages), on the rays y(-0.02 + i) and on [-0.2, 0]. The nested form
// Y_1 = y, Y_i = y + a_i h f(Y_(i-1)), y_(n+1) = y + h f(Y_s) realises R; its order is 2 for any f.
// The embedded solution y + h f(Y_(s-1)) is first order. a_2..a_s:
struct NestedTable {
  const char* name;
  std::vector<double> a;
};
const NestedTable kNestedTables[] = {
    {"SPH_IMAG2_16",
     {0.05314927124826605, 0.021557620581846713, 0.06205374689123856, 0.04538412248728265,
      0.07370395705020476, 0.07315071012715715, 0.08983397884725844, 0.10776054219845867,
      0.1139763894948162, 0.15509171402589972, 0.15455979493066116, 0.2297395547079184,
      0.23763754837648018, 0.38228100140898946, 0.5}},
    // `--stages 11 --eps 0.003 --real 2.5 --no-axis`: |R| <= 1 on the rays y(-0.003 + i) up to
    // Y = 9.9456 (0.904 per stage) and on [-2.5, 0], not on the axis itself (|R| <= 1.169 there):
    // for spectra whose acoustic modes are damped, as the impact's (docs/integrators.md).
    {"SPH_DAMPED2_11",
     {0.0796467632455041, 0.0398529679238078, 0.10103253843948688, 0.08560470616769694,
      0.13429351019403263, 0.14527285551552027, 0.19363455519577005, 0.24304642479334426,
      0.3302432431555435, 0.5}},
};

ErkTable from_nested(const NestedTable& n) {
  ErkTable t;
  t.name = n.name;
  t.source = "crownsph (scripts/design_imaginary_table.py)";
  t.stages = static_cast<int>(n.a.size()) + 1;
  t.order = 2;
  t.embedded_order = 1;
  const int s = t.stages;
  t.A.assign(static_cast<std::size_t>(s * s), 0.0);
  t.b.assign(static_cast<std::size_t>(s), 0.0);
  t.c.assign(static_cast<std::size_t>(s), 0.0);
  t.d = t.b;
  for (int i = 1; i < s; ++i) {
    t.A[static_cast<std::size_t>(i * s + i - 1)] = n.a[static_cast<std::size_t>(i - 1)];
    t.c[static_cast<std::size_t>(i)] = n.a[static_cast<std::size_t>(i - 1)];
  }
  t.b[static_cast<std::size_t>(s - 1)] = 1.0;
  t.d[static_cast<std::size_t>(s - 2)] = 1.0;
  return t;
}

std::string strip_prefix(const std::string& name) {
  return name.rfind("ARKODE_", 0) == 0 ? name.substr(7) : name;
}

ErkTable from_arkode(const std::string& name, ARKodeButcherTable B) {
  ErkTable t;
  t.name = name;
  t.source = "ARKODE 6.4";
  t.stages = B->stages;
  t.order = B->q;
  t.embedded_order = B->d ? B->p : 0;
  for (int i = 0; i < t.stages; ++i) {
    for (int j = 0; j < t.stages; ++j) t.A.push_back(B->A[i][j]);
    t.b.push_back(B->b[i]);
    t.c.push_back(B->c[i]);
    if (B->d) t.d.push_back(B->d[i]);
  }
  return t;
}

ErkTable from_own(const OwnTable& o) {
  ErkTable t;
  t.name = o.name;
  t.source = "Ranocha, Dalcin, Parsani & Ketcheson (2022)";
  t.stages = static_cast<int>(o.b.size());
  t.order = o.order;
  t.embedded_order = o.embedded_order;
  for (const auto& row : o.A) t.A.insert(t.A.end(), row.begin(), row.end());
  t.b = o.b;
  t.c = o.c;
  t.d = o.d;
  return t;
}

}  // namespace

bool ErkTable::fsal() const {
  const int s = stages;
  bool last_row_is_b = true;
  for (int j = 0; j < s; ++j) last_row_is_b = last_row_is_b && a(s - 1, j) == b[j];
  return last_row_is_b && c[s - 1] == 1.0;
}

std::vector<std::string> erk_table_names() {
  std::vector<std::string> names(std::begin(kArkodeTables), std::end(kArkodeTables));
  for (const auto& o : kOwnTables) names.emplace_back(o.name);
  for (const auto& n : kNestedTables) names.emplace_back(n.name);
  return names;
}

ErkTable erk_table(const std::string& given) {
  const std::string name = strip_prefix(given);
  for (const auto& o : kOwnTables)
    if (name == o.name) return from_own(o);
  for (const auto& n : kNestedTables)
    if (name == n.name) return from_nested(n);
  if (std::find(std::begin(kArkodeTables), std::end(kArkodeTables), name) !=
      std::end(kArkodeTables)) {
    const ButcherTable B(ARKodeButcherTable_LoadERKByName(("ARKODE_" + name).c_str()));
    if (B) return from_arkode(name, B.get());
  }
  std::string known;
  for (const auto& n : erk_table_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("'" + given +
                              "' is not a known explicit Runge-Kutta table; known: " + known);
}

ErkTable pc_table() {
  ErkTable t;
  t.name = "pc";
  t.source = "MODEL.md section 4 (the explicit midpoint rule)";
  t.stages = 2;
  t.order = 2;
  t.A = {0.0, 0.0, 0.5, 0.0};
  t.b = {0.0, 1.0};
  t.c = {0.0, 0.5};
  return t;
}

std::vector<double> stability_polynomial(const ErkTable& t) {
  // gamma_k = b A^(k-1) 1; A is strictly lower triangular, so A^s = 0 and deg R <= s.
  const int s = t.stages;
  std::vector<double> gamma{1.0}, v(static_cast<std::size_t>(s), 1.0), w(v.size());
  for (int k = 1; k <= s; ++k) {
    double g = 0;
    for (int i = 0; i < s; ++i) g += t.b[i] * v[i];
    gamma.push_back(g);
    for (int i = 0; i < s; ++i) {
      w[i] = 0;
      for (int j = 0; j < i; ++j) w[i] += t.a(i, j) * v[j];
    }
    v.swap(w);
  }
  while (gamma.size() > 1 && gamma.back() == 0.0) gamma.pop_back();
  return gamma;
}

std::complex<double> stability_function(const std::vector<double>& gamma, std::complex<double> z) {
  std::complex<double> r = 0;
  for (auto g = gamma.rbegin(); g != gamma.rend(); ++g) r = r * z + *g;  // Horner
  return r;
}

double last_good_before_failure(const std::function<bool(double)>& ok, double upper, int n) {
  const double d = upper / n;
  for (int k = 1; k <= n; ++k) {
    if (ok(k * d)) continue;
    double lo = (k - 1) * d, hi = k * d;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (ok(mid) ? lo : hi) = mid;
    }
    return lo;
  }
  return upper;
}

double stability_radius(const std::vector<double>& gamma, double theta, double r_max) {
  const std::complex<double> dir = std::polar(1.0, theta);
  if (dir.real() > 1e-12) throw std::invalid_argument("stability_radius: a right-half-plane ray");
  return last_good_before_failure(
      [&](double r) { return std::abs(stability_function(gamma, r * dir)) <= 1 + 1e-12; }, r_max,
      20000);
}

ButcherTable make_butcher_table(const ErkTable& t) {
  std::vector<double> A = t.A, b = t.b, c = t.c, d = t.d;
  ButcherTable B(ARKodeButcherTable_Create(t.stages, t.order, t.embedded_order, c.data(), A.data(),
                                           b.data(), d.empty() ? nullptr : d.data()));
  if (!B) throw std::runtime_error("ARKodeButcherTable_Create failed for " + t.name);
  return B;
}

}  // namespace crownsph
