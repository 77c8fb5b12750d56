#pragma once
// A physical term of f (MODEL.md section 2) as one unit, in the manner of PySPH's equations: each
// term lives in its own file under src/terms/ and declares there
//   - its scene keys in [physics] (read and checked by `read`, reported as unused when it is off),
//   - the arrays it owns (ParticleArrays::add_field, when it is made),
//   - what it needs (TermNeeds: the fluid's neighbour lists, the walls' full lists, the stress),
//   - its passes (`fields` before the pair loop of (4), (8), (9); `rates` after it),
//   - its step bound.
// One line in src/terms/registry.def registers it. The right-hand side composes the terms that a
// scene turns on, in the order of that list; a term that is off is never made and costs nothing.
// Continuity, pressure and gravity are not terms: they are the model itself.
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "crownsph/model/particles.hpp"
#include "crownsph/neighbours/neighbours.hpp"
#include "crownsph/scene/scene.hpp"

namespace crownsph {

class Ghosts;
namespace scene_detail {
class TableReader;
}

// The scene file's [physics] table as a term sees it: every error names the file, line and key.
class KeyReader {
 public:
  KeyReader(scene_detail::TableReader& t, Scene& s) : t_(t), s_(s) {}
  bool has(const std::string& key) const;
  bool boolean(const std::string& key, bool fallback);
  double number(const std::string& key, double fallback);
  int integer(const std::string& key, int fallback);
  // One of `allowed`, else an error listing them.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed);
  // A finite number > 0 (positive), >= 0 (non_negative), or in [lo, hi] (in_range).
  double positive(const std::string& key, double fallback);
  double non_negative(const std::string& key, double fallback);
  double in_range(const std::string& key, double fallback, double lo, double hi);
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // `key`, when given, is an error ("not used by `because`") unless `used`; a warning instead
  // when `choice_key` came from --set and `key` from the file (the user changed the choice).
  void unused(const std::string& key, bool used, const std::string& choice_key,
              const std::string& because);
  const Scene& scene() const { return s_; }

 private:
  scene_detail::TableReader& t_;
  Scene& s_;
};

// A term's values of its keys (each term derives its own).
struct TermSettings {
  virtual ~TermSettings() = default;
  bool replaces_mls = false;  // this term corrects the density (delta-SPH): MLS defaults to off
};

struct TermNeeds {
  bool fluid_lists = false;  // reads the fluid's neighbour lists (the pair loop then reads them
                             // too instead of filtering its candidates on the fly)
  bool wall_lists = false;   // reads every neighbour of a wall particle, not only the fluid ones
  bool stress = false;       // adds a tensor to the stress S of the momentum equation (8)
};

// The fused pair loop of continuity (4), momentum (8) and XSPH (9) (forces.cpp), compiled once
// per combination of these bits so that a bit that is off costs nothing per pair. A term that
// acts per pair inside (8) or (9) turns its bit on; its few lines live in that loop.
enum PairBits : unsigned {
  kPairPressure = 1,
  kPairStress = 2,
  kPairPi = 4,
  kPairXsph = 8,
  kPairShift = 16
};
// Particle shifting's pair sums (shifting.cpp), kShiftSums per fluid particle, in this order:
// M_i = sum_j V_j r_ji (x) grad_i W_ij (xx, xy, yy); sum_j V_j [1 + R (W_ij / W(d0))^4] grad_i W_ij
// (x, y); the difference gradients sum_j V_j (phi_j - phi_i) grad_i W_ij of u (x, y), v (x, y)
// and rho (x, y; over the fluid only).
inline constexpr std::size_t kShiftSums = 11;
struct PairCoefficients {
  double alpha = 0, beta = 0;                 // artificial viscosity Pi_ij (6)
  double xsph_epsilon = 0;                    // XSPH (9)
  double shift_r = 0, shift_inv_w_d0 = 0;     // shifting: R and 1 / W(d0) [m^2]
  std::vector<double>* shift_sums = nullptr;  // shifting's buffer, resized by the pair loop
};

struct TermContext {
  ParticleArrays& P;
  const NeighbourList& nl;  // fluid and wall particles' lists (self included)
  const Ghosts& ghosts;     // refresh a field's ghosts after computing it
  const ModelParams& mp;
};

class Term {
 public:
  virtual ~Term() = default;
  virtual TermNeeds needs() const { return {}; }
  // Bits of the pair loop it turns on, and their coefficients.
  virtual unsigned pair_bits() const { return 0; }
  virtual void coefficients(PairCoefficients& /*c*/) const {}
  // Before the pair loop: per-particle fields that it or later terms read. A stress term adds its
  // tensor to P.sxx, P.sxy, P.syy (zeroed before, ghosts refreshed after, by the right-hand side).
  virtual void fields(TermContext& /*ctx*/) {}
  // After the pair loop: adds this term's rates to dy/dt (state layout, rhs.hpp).
  virtual void rates(TermContext& /*ctx*/, double* /*ydot*/) {}
  // Its explicit step bound [s] at the last evaluation (MODEL.md section 4); infinity if none.
  virtual double step_bound(const ModelParams& /*mp*/, const IntegratorSpec& /*ig*/) const {
    return std::numeric_limits<double>::infinity();
  }
  // Events it counts over the run (e.g. antuono's fallbacks), by name, for summary.json.
  virtual std::vector<std::pair<std::string, long>> counters() const { return {}; }
};

struct TermType {
  const char* name;        // in pass statistics, summary.json and docs
  const char* bound_name;  // its step bound's name in `crownsph info` ("" if it sets none)
  // Reads and checks its keys (every key it owns is asked for here, whether it is on or not).
  std::shared_ptr<const TermSettings> (*read)(KeyReader& keys);
  // After the whole scene is read (fluid.mu may come from paper.Oh): "" if the term is on, else
  // why not, as {the key that turns it off, the reason}, for unused-key messages.
  std::pair<std::string, std::string> (*off)(const Scene& s, const TermSettings& settings);
  // Its keys other than the switch that `off` names: reported as unused when the term is off.
  std::vector<std::string> keys;
  // Makes it for a run, adding the arrays it owns to P.
  std::unique_ptr<Term> (*make)(const TermSettings& settings, const Scene& s, ParticleArrays& P);
  // After the whole scene is read, if the term is on: legal but suspicious values, each a line
  // naming its key (none if null).
  std::vector<std::string> (*warnings)(const Scene& s, const TermSettings& settings) = nullptr;
};

// The registered terms, in the order of src/terms/registry.def (the order f applies them).
const std::vector<const TermType*>& term_types();

// The terms a scene turns on, made for a run (their arrays added to P), in registry order.
struct MadeTerm {
  const TermType* type;
  std::unique_ptr<Term> term;
};
std::vector<MadeTerm> make_terms(const Scene& s, ParticleArrays& P);

}  // namespace crownsph
