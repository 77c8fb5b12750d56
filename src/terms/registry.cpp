// The list of terms (registry.def) and the terms a scene turns on.
#include "crownsph/terms/term.hpp"

namespace crownsph {

#define CROWNSPH_TERM(t) extern const TermType t;
#include "registry.def"
#undef CROWNSPH_TERM

const std::vector<const TermType*>& term_types() {
  static const std::vector<const TermType*> types{
#define CROWNSPH_TERM(t) &t,
#include "registry.def"
#undef CROWNSPH_TERM
  };
  return types;
}

std::vector<MadeTerm> make_terms(const Scene& s, ParticleArrays& P) {
  std::vector<MadeTerm> out;
  for (const TermChoice& c : s.terms)
    if (c.on) out.push_back({c.type, c.type->make(*c.settings, s, P)});
  return out;
}

}  // namespace crownsph
