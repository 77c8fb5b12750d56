// XSPH (MODEL.md (9)): the particles move with their velocity smoothed over their neighbours. A
// pair term, so its lines live in the fused pair loop (forces.cpp, kPairXsph); this file
// declares it. Keys: physics.xsph (on/off), xsph_epsilon [-], in [0, 1].
#include "crownsph/terms/term.hpp"

namespace crownsph {

namespace {

struct Settings : TermSettings {
  bool on = true;
  double epsilon = 0.5;
};

class Xsph final : public Term {
 public:
  explicit Xsph(const Settings& s) : s_(s) {}
  unsigned pair_bits() const override { return kPairXsph; }
  void coefficients(PairCoefficients& c) const override { c.xsph_epsilon = s_.epsilon; }

 private:
  Settings s_;
};

std::shared_ptr<const TermSettings> read(KeyReader& k) {
  auto s = std::make_shared<Settings>();
  s->on = k.boolean("xsph", true);
  s->epsilon = k.in_range("xsph_epsilon", s->epsilon, 0.0, 1.0);
  return s;
}

std::pair<std::string, std::string> off(const Scene& /*scene*/, const TermSettings& t) {
  if (!static_cast<const Settings&>(t).on) return {"xsph", "physics.xsph = false"};
  return {};
}

std::unique_ptr<Term> make(const TermSettings& t, const Scene& /*scene*/, ParticleArrays& /*P*/) {
  return std::make_unique<Xsph>(static_cast<const Settings&>(t));
}

}  // namespace

extern const TermType kXsphTerm{"xsph", "", read, off, {"xsph_epsilon"}, make};

}  // namespace crownsph
