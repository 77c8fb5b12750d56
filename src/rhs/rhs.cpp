#include "crownsph/rhs.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "crownsph/walls.hpp"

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
  PassTimer(PassStats& s, Pass p) : s_(s), p_(p), t0_(omp_get_wtime()) {}
  ~PassTimer() {
    s_.seconds[p_] += omp_get_wtime() - t0_;
    ++s_.runs[p_];
  }

 private:
  PassStats& s_;
  Pass p_;
  double t0_;
};

}  // namespace

ModelParams model_params(const Scene& s, const Layout& L) {
  const auto& ph = s.physics;
  const double scale = ph.surface_delta == "flat"
                           ? 1.0 / flat_surface_band_integral(s.h_over_d0, ph.normal_threshold)
                           : 1.0;
  return {s.fluid.rho0,
          s.fluid.c,
          s.fluid.mu,
          s.fluid.sigma,
          s.fluid.gravity,
          s.fluid.gravity_x,
          ph.alpha_pi,
          ph.beta_pi,
          ph.xsph_epsilon,
          ph.deviatoric,
          L.h,
          L.d0,
          scale,
          ph.normal_threshold,
          ph.curvature_smoothing,
          ph.pressure,
          ph.viscosity && s.fluid.mu > 0,
          ph.artificial_viscosity,
          ph.surface_tension && s.fluid.sigma > 0,
          ph.gravity,
          ph.xsph,
          ph.mls,
          ph.surface_form == "csf",
          ph.viscous_form == "morris",
          ph.wall_tension,
          ph.density_diffusion == "molteni"     ? DensityDiffusion::Molteni
          : ph.density_diffusion == "antuono"   ? DensityDiffusion::Antuono
          : ph.density_diffusion == "fourtakas" ? DensityDiffusion::Fourtakas
                                                : DensityDiffusion::None,
          ph.delta};
}

void pack_initial_state(const FluidSet& f, double* y) {
  const std::size_t n = f.size();
  std::copy(f.x.begin(), f.x.end(), y);
  std::copy(f.y.begin(), f.y.end(), y + n);
  std::copy(f.u.begin(), f.u.end(), y + 2 * n);
  std::copy(f.v.begin(), f.v.end(), y + 3 * n);
  std::copy(f.rho.begin(), f.rho.end(), y + 4 * n);
}

RightHandSide::RightHandSide(const ModelParams& params, const Layout& layout)
    : mp_(params),
      layout_(layout),
      kernel_(layout.h),
      nf_(layout.fluid.size()),
      ghosts_(layout.ghosts),
      skin_(kSkinOverH * layout.h),
      fused_(can_fuse()) {
  const auto& W = layout.walls;
  P_.nf = nf_;
  P_.nw = W.size();
  // Ghosts get room when they are first chosen (Ghosts::select), and more only when more are
  // needed than ever before.
  P_.resize(nf_ + P_.nw);
  std::fill(P_.m.begin(), P_.m.begin() + nf_, layout.fluid.mass);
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
  shift_x_.assign(nf_, 0.0);
  shift_y_.assign(nf_, 0.0);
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
// since they were built (walls are fixed; images move with their sources). NaN: rebuild.
bool RightHandSide::lists_valid() const {
  if (!built_ || outside_built_ > 0) return false;
  const double limit = 0.25 * skin_ * skin_;
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::size_t i = 0; i < nf_; ++i) {
    const double dx = P_.x[i] - x_built_[i], dy = P_.y[i] - y_built_[i], d2 = dx * dx + dy * dy;
    worst = std::max(worst, d2 == d2 ? d2 : std::numeric_limits<double>::infinity());
  }
  return worst <= limit;
}

// Ghosts within reach + skin / 2 of an edge: a superset that stays valid as long as the lists.
void RightHandSide::rebuild_lists(const double* y) {
  const double reach = kernel_.support() + skin_;
  wrap_periodic(y);
  ghosts_.select(P_, kernel_.support() + 0.5 * skin_);
  cells_.build(P_.x.data(), P_.y.data(), P_.size(), layout_.search_box, reach, kCellSplit);
  // The walls' lists serve the Shepard interpolation of the fluid (11), and with physical
  // viscosity also the walls' velocity gradients, which need every neighbour.
  candidates_.build(cells_, P_.x.data(), P_.y.data(), P_.targets(), reach, P_.kind.data(),
                    mp_.viscosity ? P_.targets() : nf_);
  if (P_.nw > 0)  // the probes are fixed: the fluid may come skin / 2 nearer
    probe_candidates_.build(cells_, probe_x_.data(), probe_y_.data(), P_.nw,
                            kernel_.support() + 0.5 * skin_, P_.kind.data(), 0);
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
  if (P_.nw > 0) {
    PassTimer t(stats_, kPassWalls);
    update_walls(P_, layout_.walls, nl_, probe_nl_, mp_);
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

void RightHandSide::evaluate(double /*t*/, const double* y, double* ydot) {
  prepare(y, !fused_);
  if (mp_.surface_tension) {
    {
      PassTimer t(stats_, kPassColour);
      colour_pass(P_, nl_);
      ghosts_.refresh(P_, {{&P_.colour, Parity::Even}});
    }
    PassTimer t(stats_, kPassNormals);
    surface_stress_pass(P_, nl_, mp_);
    if (mp_.surface_csf) {
      ghosts_.refresh(P_,
                      {{&P_.nx, Parity::Odd}, {&P_.ny, Parity::Even}, {&P_.nmag, Parity::Even}});
      curvature_pass(P_, nl_);
      for (int k = 0; k < mp_.curvature_smoothing; ++k) {
        ghosts_.refresh(P_, {{&P_.kappa, Parity::Even}});
        smooth_curvature(P_, nl_);
      }
    } else {
      ghosts_.refresh(P_,
                      {{&P_.sxx, Parity::Even}, {&P_.sxy, Parity::Odd}, {&P_.syy, Parity::Even}});
    }
  }
  if (mp_.viscosity && !mp_.viscous_laplacian) {
    PassTimer t(stats_, kPassGradients);
    viscous_stress_pass(P_, nl_, mp_);
    ghosts_.refresh(P_, {{&P_.txx, Parity::Even}, {&P_.txy, Parity::Odd}, {&P_.tyy, Parity::Even}});
  }
  PassTimer t(stats_, kPassForces);
  pressure_factors(P_);
  if (fused_) {
    fit_scratch();
    info_ = force_pass(P_, PairSource(candidates_, kernel_, P_.x.data(), P_.y.data(), scratch_),
                       mp_, ydot);
    pairs_ = nl_.pairs() + info_.pairs;  // the walls' pairs and the fluid's
  } else {
    info_ = force_pass(P_, PairSource(nl_), mp_, ydot);
    pairs_ = nl_.pairs();
  }
  if (mp_.viscosity && mp_.viscous_laplacian) viscous_laplacian_pass(P_, nl_, mp_, ydot);
  if (mp_.density_diffusion != DensityDiffusion::None) {
    if (mp_.density_diffusion == DensityDiffusion::Antuono) {
      diffusion_fallbacks_ += static_cast<long>(density_gradient_pass(P_, nl_));
      ghosts_.refresh(
          P_, {{&P_.drho_x, Parity::Odd}, {&P_.drho_y, Parity::Even}, {&P_.drho_ok, Parity::Even}});
    }
    density_diffusion_pass(P_, nl_, mp_, ydot);
  }
  ++evaluations_;
}

MlsStats RightHandSide::reinitialise_density(double* y) {
  prepare(y);
  PassTimer t(stats_, kPassMls);
  return mls_density(P_, nl_, kernel_, y + 4 * nf_);
}

double RightHandSide::Bounds::min() const {
  return std::min({acoustic, force, viscous, capillary});
}

RightHandSide::Bounds RightHandSide::bounds(double cfl, double force_coeff, double viscous_coeff,
                                            double capillary_coeff) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double h = mp_.h;
  Bounds b{inf, inf, inf, inf};
  b.acoustic = cfl * h / (mp_.c + info_.max_phi);
  if (info_.max_accel > 0) b.force = force_coeff * std::sqrt(h / info_.max_accel);
  if (mp_.viscosity) b.viscous = viscous_coeff * mp_.rho0 * h * h / mp_.mu;
  if (mp_.surface_tension)
    b.capillary =
        capillary_coeff * std::sqrt(mp_.rho0 * h * h * h / (2.0 * std::numbers::pi * mp_.sigma));
  return b;
}

}  // namespace crownsph
