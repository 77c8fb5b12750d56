#include "crownsph/rhs/rhs.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "crownsph/model/geometry.hpp"
#include "crownsph/walls/walls.hpp"

namespace crownsph {

namespace {

// Cells of half the candidate reach: 5 x 5 cells, fewer candidates than 3 x 3 cells of the
// reach (docs/performance.md).
constexpr int kCellSplit = 2;
// Skin of the Verlet lists, in units of h: candidates within (2 + skin) h; measured in
// docs/performance.md.
constexpr double kSkinOverH = 0.3;

class PassTimer {  // adds the wall time of one pass to the statistics
 public:
  PassTimer(PassStats& s, int p) : s_(s), p_(static_cast<std::size_t>(p)), t0_(omp_get_wtime()) {}
  ~PassTimer() {
    s_.seconds[p_] += omp_get_wtime() - t0_;
    ++s_.runs[p_];
  }

 private:
  PassStats& s_;
  std::size_t p_;
  double t0_;
};

}  // namespace

ModelParams model_params(const Scene& s, const Layout& L) {
  const auto& f = s.fluid;
  return {f.rho0,
          f.c,
          f.mu,
          f.sigma,
          f.gravity,
          f.gravity_x,
          L.h,
          L.d0,
          L.lines,
          s.physics.pressure,
          s.physics.gravity,
          s.kernel,
          L.axisymmetric};
}

long PassStats::runs_of(const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return runs[k];
  return 0;
}

void pack_initial_state(const FluidSet& f, double* y) {
  const std::size_t n = f.size();
  std::copy(f.x.begin(), f.x.end(), y);
  std::copy(f.y.begin(), f.y.end(), y + n);
  std::copy(f.u.begin(), f.u.end(), y + 2 * n);
  std::copy(f.v.begin(), f.v.end(), y + 3 * n);
  std::copy(f.rho.begin(), f.rho.end(), y + 4 * n);
}

RightHandSide::RightHandSide(const Scene& scene, const Layout& layout, const Communicator& comm)
    : mp_(model_params(scene, layout)),
      wp_(wall_params(scene, layout)),
      layout_(layout),
      comm_(comm),
      walls_anywhere_(comm.max(layout.walls.size() > 0 ? 1 : 0) > 0),
      kernel_(layout.h, scene.kernel),
      nf_(layout.fluid.size()),
      ghosts_(layout.ghosts, comm),
      skin_(kSkinOverH * layout.h) {
  P_.nf = nf_;
  P_.nw = layout.walls.size();
  P_.axisymmetric = layout.axisymmetric;
  terms_ = make_terms(scene, P_);  // their arrays join P's
  for (const MadeTerm& t : terms_) {
    const TermNeeds n = t.term->needs();
    needs_.fluid_lists = needs_.fluid_lists || n.fluid_lists;
    needs_.wall_lists = needs_.wall_lists || n.wall_lists;
    needs_.stress = needs_.stress || n.stress;
    pair_bits_ |= t.term->pair_bits();
    t.term->coefficients(pair_coefficients_);
    stats_.names.emplace_back(t.type->name);
    stats_.runs.push_back(0);
    stats_.seconds.push_back(0.0);
  }
  if (needs_.stress) pair_bits_ |= kPairStress;
  needs_.fluid_lists = needs_.fluid_lists || mp_.axisymmetric;  // the hoop pass reads them
  fused_ = can_fuse();
  repartition();
}

// The layout's particles into P: fluid slots (their state comes with each y), then the fixed
// walls. Ghosts get room when they are first chosen (Ghosts::select), and more only when more
// are needed than ever before.
void RightHandSide::repartition() {
  const auto& W = layout_.walls;
  nf_ = layout_.fluid.size();
  P_.nf = nf_;
  P_.nw = W.size();
  P_.ng = 0;
  P_.resize(nf_ + P_.nw);
  std::fill(P_.m.begin(), P_.m.begin() + nf_, layout_.fluid.mass);
  ring_m_.clear();  // axisymmetric: each ring's mass per radian, m x_i at the layout's radius
  if (layout_.axisymmetric)
    for (std::size_t i = 0; i < nf_; ++i)
      ring_m_.push_back(layout_.fluid.mass * layout_.fluid.x[i]);
  std::fill(P_.kind.begin(), P_.kind.begin() + nf_, Kind::Fluid);
  for (std::size_t k = 0; k < P_.nw; ++k) {
    P_.x[nf_ + k] = W.x[k];
    P_.y[nf_ + k] = W.y[k];
    P_.m[nf_ + k] = W.mass;
    P_.kind[nf_ + k] = W.kind[k];
    P_.rho[nf_ + k] = mp_.rho0;
    P_.vol[nf_ + k] = W.mass / mp_.rho0;
  }
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  probe_x_.assign(P_.nw, nan);
  probe_y_.assign(P_.nw, nan);
  for (std::size_t k = 0; k < P_.nw; ++k)
    if (W.kind[k] == Kind::WallI) probe_x_[k] = W.probe_x[k], probe_y_[k] = W.probe_y[k];
  x_built_.assign(nf_, 0.0);
  y_built_.assign(nf_, 0.0);
  if (!comm_.alone()) {  // the one-process order: the fluid, then the walls (Layout's numbers)
    const auto fluid_total = static_cast<std::size_t>(comm_.sum(static_cast<long>(nf_)));
    key_.assign(P_.size(), 0.0);
    for (std::size_t i = 0; i < nf_; ++i) key_[i] = static_cast<double>(layout_.global_fluid[i]);
    for (std::size_t k = 0; k < P_.nw; ++k)
      key_[nf_ + k] = static_cast<double>(fluid_total + layout_.global_walls[k]);
  }
  // Periodic wraps start from none: the first rebuild (next) finds each particle's own.
  shift_x_.assign(nf_, 0.0);
  shift_y_.assign(nf_, 0.0);
  built_ = false;
}

void RightHandSide::load(const double* y) {
  PassTimer t(stats_, kPassSetup);
  const std::size_t n = nf_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    P_.x[i] = y[i] + shift_x_[i];  // shifts: periodic wraps, fixed between rebuilds
    P_.y[i] = y[n + i] + shift_y_[i];
    P_.u[i] = y[2 * n + i];
    P_.v[i] = y[3 * n + i];
    P_.rho[i] = y[4 * n + i];
    P_.p[i] = mp_.p_of_rho(P_.rho[i]);
    if (!ring_m_.empty()) P_.m[i] = ring_m_[i] / hoop_radius(P_.x[i], mp_.d0);  // geometry.hpp
    P_.vol[i] = P_.m[i] / P_.rho[i];
  }
}

// A fluid particle that has left the periodic box through one side re-enters through the other:
// its position in f is moved by a whole period, here only, so that between rebuilds positions
// change continuously (the Verlet test sees the move, not the wrap) and the state y itself, which
// the integrators see, never jumps.
void RightHandSide::wrap_periodic(const double* y) {
  const GhostSpec& g = ghosts_.spec();
  for (int axis = 0; axis < 2; ++axis) {
    if (!g.periodic(axis)) continue;
    std::vector<double>& pos = axis == 0 ? P_.x : P_.y;
    std::vector<double>& shift = axis == 0 ? shift_x_ : shift_y_;
    const double l = g.length(axis);
    const double* ya = y + static_cast<std::size_t>(axis) * nf_;
    for (std::size_t i = 0; i < nf_; ++i) {
      shift[i] = l * std::round((shift[i] + g.wrap(axis, pos[i]) - pos[i]) / l);  // whole periods
      pos[i] = ya[i] + shift[i];
    }
  }
}

// The lists still hold every pair within 2h if no fluid particle has moved more than skin / 2
// since they were built (walls are fixed; images and halo move with their sources). NaN:
// rebuild. Every process rebuilds when one must: the halo is chosen anew.
bool RightHandSide::lists_valid() const {
  const double limit = 0.25 * skin_ * skin_;
  double worst = built_ && outside_built_ == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  if (worst == 0.0) {
#pragma omp parallel for schedule(static) reduction(max : worst)
    for (std::size_t i = 0; i < nf_; ++i) {
      const double dx = P_.x[i] - x_built_[i], dy = P_.y[i] - y_built_[i], d2 = dx * dx + dy * dy;
      worst = std::max(worst, d2 == d2 ? d2 : std::numeric_limits<double>::infinity());
    }
  }
  return comm_.all(worst <= limit);  // one reduction per evaluation over the processes
}

// The box of the points this process evaluates neighbourhoods of: its fluid, walls and probes
// (empty, min > max, when it holds none).
Box RightHandSide::own_extent() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Box e{inf, -inf, inf, -inf};
  auto add = [&e](double x, double y) {
    e = {std::min(e.x_min, x), std::max(e.x_max, x), std::min(e.y_min, y), std::max(e.y_max, y)};
  };
  for (std::size_t i = 0; i < P_.targets(); ++i) add(P_.x[i], P_.y[i]);
  for (std::size_t k = 0; k < P_.nw; ++k)
    if (probe_x_[k] == probe_x_[k]) add(probe_x_[k], probe_y_[k]);
  return e;
}

// Images within reach + skin / 2 of an edge: a superset that stays valid as long as the lists.
// The halo within reach + skin of this process's box: both it and they may move skin / 2.
void RightHandSide::rebuild_lists(const double* y) {
  const double reach = kernel_.support() + skin_;
  wrap_periodic(y);
  const bool keyed = !comm_.alone();
  ghosts_.select(P_, kernel_.support() + 0.5 * skin_, keyed ? own_extent() : Box{}, reach,
                 keyed ? &key_ : nullptr, static_cast<double>(layout_.global_particles));
  const double* key = keyed ? key_.data() : nullptr;
  cells_.build(P_.x.data(), P_.y.data(), P_.size(), layout_.search_box, reach, kCellSplit);
  // The walls' lists serve the Shepard interpolation of the fluid (11), and for a term that
  // needs them (the viscous stress: the walls' velocity gradients) every neighbour.
  candidates_.build(cells_, P_.x.data(), P_.y.data(), P_.targets(), reach, P_.kind.data(),
                    needs_.wall_lists ? P_.targets() : nf_, key);
  if (P_.nw > 0)  // the probes are fixed: the fluid may come skin / 2 nearer
    probe_candidates_.build(cells_, probe_x_.data(), probe_y_.data(), P_.nw,
                            kernel_.support() + 0.5 * skin_, P_.kind.data(), 0, key);
  std::copy(P_.x.begin(), P_.x.begin() + static_cast<std::ptrdiff_t>(nf_), x_built_.begin());
  std::copy(P_.y.begin(), P_.y.begin() + static_cast<std::ptrdiff_t>(nf_), y_built_.begin());
  outside_built_ = cells_.outside();
  built_ = true;
  ++rebuilds_;
}

void RightHandSide::prepare(const double* y) {
  prepare(y, true);
}

void RightHandSide::prepare(const double* y, bool fluid_lists) {
  load(y);
  if (lists_valid()) {
    ghosts_.refresh_state(P_);  // the same ghosts, at their sources' new state
  } else {
    PassTimer t(stats_, kPassLists);
    rebuild_lists(y);
  }
  {
    PassTimer t(stats_, kPassNeighbours);
    candidates_.filter(kernel_, P_.x.data(), P_.y.data(), P_.x.data(), P_.y.data(), nl_,
                       fluid_lists ? 0 : nf_);
    if (P_.nw > 0)
      probe_candidates_.filter(kernel_, probe_x_.data(), probe_y_.data(), P_.x.data(), P_.y.data(),
                               probe_nl_);
  }
  if (walls_anywhere_) {
    PassTimer t(stats_, kPassWalls);
    update_walls(P_, layout_.walls, nl_, probe_nl_, mp_, wp_);
    ghosts_.refresh_state(P_);  // wall ghosts take the new wall values
  }
}

// Room in each thread's scratch for the most candidates of any particle; grows only (when the
// lists or the number of threads grow).
void RightHandSide::fit_scratch() {
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  const std::size_t n = candidates_.max_candidates();
  if (scratch_.size() < threads) scratch_.resize(threads);
  for (auto& s : scratch_) s.fit(n);
}

// Before the pair loop: the terms' fields, and the stress S of (8) that the stress terms add up.
void RightHandSide::run_term_fields() {
  if (needs_.stress) {
    const std::size_t n = P_.targets();
    std::fill_n(P_.sxx.begin(), n, 0.0);
    std::fill_n(P_.sxy.begin(), n, 0.0);
    std::fill_n(P_.syy.begin(), n, 0.0);
    if (P_.axisymmetric) std::fill_n(P_.stt.begin(), n, 0.0);
  }
  TermContext c{P_, nl_, ghosts_, mp_};
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    PassTimer t(stats_, kFixedPasses + static_cast<int>(k));
    terms_[k].term->fields(c);
  }
  if (needs_.stress)
    ghosts_.refresh(P_, {{&P_.sxx, Parity::Even}, {&P_.sxy, Parity::Odd}, {&P_.syy, Parity::Even}});
}

// After the pair loop: the terms' own rates. Runs are counted once per evaluation, in fields.
void RightHandSide::run_term_rates(double* ydot) {
  TermContext c{P_, nl_, ghosts_, mp_};
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    const double t0 = omp_get_wtime();
    terms_[k].term->rates(c, ydot);
    stats_.seconds[kFixedPasses + k] += omp_get_wtime() - t0;
  }
}

void RightHandSide::evaluate(double /*t*/, const double* y, double* ydot) {
  prepare(y, !fused_);
  run_term_fields();
  {
    PassTimer t(stats_, kPassForces);
    pressure_factors(P_);
    if (fused_) {
      fit_scratch();
      const PairSource pairs(candidates_, kernel_, P_.x.data(), P_.y.data(), scratch_);
      info_ = force_pass(P_, pairs, mp_, pair_bits_, pair_coefficients_, ydot);
      pairs_ = nl_.pairs() + info_.pairs;  // the walls' pairs and the fluid's
    } else {
      info_ = force_pass(P_, PairSource(nl_), mp_, pair_bits_, pair_coefficients_, ydot);
      pairs_ = nl_.pairs();
    }
  }
  run_term_rates(ydot);
  if (mp_.axisymmetric) add_hoop_terms(P_, nl_, mp_, needs_.stress, ydot);
  ++evaluations_;
}

std::vector<std::pair<std::string, long>> RightHandSide::term_counters() const {
  std::vector<std::pair<std::string, long>> out;
  for (const MadeTerm& t : terms_)
    for (const auto& [name, n] : t.term->counters())
      out.emplace_back(std::string(t.type->name) + "." + name, n);
  return out;
}

MlsStats RightHandSide::reinitialise_density(double* y) {
  prepare(y);
  PassTimer t(stats_, kPassMls);
  return mls_density(P_, nl_, kernel_, y + 4 * nf_);
}

double RightHandSide::Bounds::min() const {
  double m = std::min(acoustic, force);
  for (const auto& [name, dt] : terms) m = std::min(m, dt);
  return m;
}

double RightHandSide::Bounds::of(const std::string& name) const {
  for (const auto& [n, dt] : terms)
    if (n == name) return dt;
  return std::numeric_limits<double>::infinity();
}

RightHandSide::Bounds RightHandSide::bounds(const IntegratorSpec& ig) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double h = mp_.h;
  Bounds b{ig.cfl * h / (mp_.c + info_.max_phi), inf, {}};
  if (info_.max_accel > 0) b.force = ig.force_coeff * std::sqrt(h / info_.max_accel);
  for (const MadeTerm& t : terms_)
    if (*t.type->bound_name != '\0')
      b.terms.emplace_back(t.type->bound_name, t.term->step_bound(mp_, ig));
  if (comm_.alone()) return b;
  std::vector<double> all{b.acoustic, b.force};  // the smallest over the processes
  for (const auto& [name, dt] : b.terms) all.push_back(dt);
  comm_.min(all);
  b.acoustic = all[0], b.force = all[1];
  for (std::size_t k = 0; k < b.terms.size(); ++k) b.terms[k].second = all[2 + k];
  return b;
}

}  // namespace crownsph
