// Artificial viscosity Pi_ij (MODEL.md (6)) in the momentum equation (8): a pair term, so its
// lines live in the fused pair loop (forces.cpp, kPairPi); this file declares it.
// Keys: physics.artificial_viscosity (on/off), alpha_pi, beta_pi [-].
#include "crownsph/terms/term.hpp"

namespace crownsph {

namespace {

struct Settings : TermSettings {
  bool on = true;
  double alpha = 1.0, beta = 1.0;
};

class ArtificialViscosity final : public Term {
 public:
  explicit ArtificialViscosity(const Settings& s) : s_(s) {}
  unsigned pair_bits() const override { return kPairPi; }
  void coefficients(PairCoefficients& c) const override {
    c.alpha = s_.alpha;
    c.beta = s_.beta;
  }

 private:
  Settings s_;
};

std::shared_ptr<const TermSettings> read(KeyReader& k) {
  auto s = std::make_shared<Settings>();
  s->on = k.boolean("artificial_viscosity", true);
  s->alpha = k.non_negative("alpha_pi", s->alpha);
  s->beta = k.non_negative("beta_pi", s->beta);
  return s;
}

std::pair<std::string, std::string> off(const Scene& /*scene*/, const TermSettings& t) {
  if (!static_cast<const Settings&>(t).on)
    return {"artificial_viscosity", "physics.artificial_viscosity = false"};
  return {};
}

std::unique_ptr<Term> make(const TermSettings& t, const Scene& /*scene*/, ParticleArrays& /*P*/) {
  return std::make_unique<ArtificialViscosity>(static_cast<const Settings&>(t));
}

}  // namespace

extern const TermType kArtificialViscosityTerm{"artificial_viscosity",  "",  read, off,
                                               {"alpha_pi", "beta_pi"}, make};

}  // namespace crownsph
