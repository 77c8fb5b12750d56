// physics.surface_form = "stress": the surface stress (7) of MODEL.md as written, phi_i =
// sigma |n_i| (I - n^_i n^_i) where |n_i| > 0.01 / h, added to S in the momentum equation (8).
// The paper scenes' form; on a free surface it captures 0.23 of sigma/R (docs/validation.md).
#include "crownsph/ghosts/ghosts.hpp"
#include "crownsph/terms/surface/surface.hpp"

namespace crownsph::surface {
namespace {

constexpr double kThreshold = 0.01;  // zeta h (MODEL.md)

class PaperStress final : public Term {
 public:
  explicit PaperStress(ParticleArrays& P) : colour_(P.add_field("colour")) {}

  TermNeeds needs() const override { return {.fluid_lists = true, .stress = true}; }

  // S's ghosts are refreshed by the right-hand side after the terms' fields.
  void fields(TermContext& c) override {
    ParticleArrays& P = c.P;
    colour(P, c.nl, P.field(colour_).data());
    c.ghosts.refresh(P, {{&P.field(colour_), Parity::Even}});
    const double zeta = kThreshold / c.mp.h, sigma = c.mp.sigma;
    each_normal(P, c.nl, P.field(colour_).data(),
                [&](std::size_t i, double nx, double ny, double n) {
                  if (!(n > zeta)) return;
                  const double ex = nx / n, ey = ny / n, k = sigma * n;
                  P.sxx[i] += k * (1.0 - ex * ex);
                  P.sxy[i] += -k * ex * ey;
                  P.syy[i] += k * (1.0 - ey * ey);
                });
  }

  double step_bound(const ModelParams& mp, const IntegratorSpec& ig) const override {
    return capillary_bound(mp, ig, 1.0);
  }

 private:
  ParticleArrays::FieldId colour_;
};

}  // namespace

std::unique_ptr<Term> make_paper_stress(ParticleArrays& P) {
  return std::make_unique<PaperStress>(P);
}

}  // namespace crownsph::surface
