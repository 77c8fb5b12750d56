// The surface-tension term (MODEL.md (7); docs/model.md, "Surface tension"): its keys,
// physics.surface_tension (on/off) and physics.surface_form, one of
//   "stress"   the stress (7) as MODEL.md writes it, the paper scenes' (paper_stress.cpp),
//   "csf"      Morris' continuum surface force (csf.cpp),
//   "pairwise" the momentum-conserving pair tension (pair_tension.cpp).
// Each form has fixed settings; the keys of the variants tried before are errors naming why.
// Step bound: capillary (MODEL.md section 4).
#include <cstdio>

#include "crownsph/terms/surface/surface.hpp"

namespace crownsph {
namespace {

enum class Form { Stress, Csf, Pairwise };

struct Settings : TermSettings {
  bool on = true;
  Form form = Form::Stress;
};

// The keys of the retired variants (docs/validation.md, "Tried and dropped"), and what replaced
// each.
constexpr const char* kRetired[][2] = {
    {"surface_delta",
     "each form has its delta: (7) |n|, csf the flat one, pairwise the interface one"},
    {"normal_threshold",
     "each form has its threshold: 0.01/h for (7) (MODEL.md), 0.03/h for csf and pairwise"},
    {"curvature_smoothing", "csf smooths its curvature by six passes"},
    {"pair_share", "the pair tension's share is the colour's deficiency"},
    {"pair_calibration", "the pair tension is calibrated with the band's pressures"},
    {"tolman_correction", "it broke discs that start on the lattice"},
    {"bulk_core", "the pair tension's bulk core is 0.25 sigma"},
    {"band_bulk_core", "the pair tension's band-bulk core starts at 0.95 d0"},
};

std::shared_ptr<const TermSettings> read(KeyReader& k) {
  for (const auto& [key, why] : kRetired)
    if (k.has(key))
      k.fail(key, std::string("removed (docs/validation.md, \"Tried and dropped\"): ") + why);
  auto s = std::make_shared<Settings>();
  s->on = k.boolean("surface_tension", true);
  const std::string form = k.choice("surface_form", "stress", {"stress", "csf", "pairwise"});
  s->form = form == "csf" ? Form::Csf : form == "pairwise" ? Form::Pairwise : Form::Stress;
  return s;
}

std::pair<std::string, std::string> off(const Scene& scene, const TermSettings& t) {
  const auto& s = static_cast<const Settings&>(t);
  if (!s.on) return {"surface_tension", "physics.surface_tension = false"};
  if (!(scene.fluid.sigma > 0)) return {"surface_tension", "surface tension with fluid.sigma = 0"};
  // Not yet axisymmetric: a drop on the axis breaks at its poles within 0.6 ms with every form,
  // with or without the azimuthal curvature, MLS or delta-SPH (docs/model.md, "Axisymmetric").
  if (scene.domain.axisymmetric)
    scene.fail("fluid.sigma",
               "surface tension is not yet available in an axisymmetric scene (docs/model.md): "
               "set fluid.sigma = 0 or physics.surface_tension = false");
  return {};
}

// The pair tension's outer row carries the face's stress sigma / d0 in its compression: the square
// drop at L/40 and L/80 broke at its start at rho0 c^2 d0 / sigma = 17 and 8.6 and held at 24.7 and
// 34 (docs/validation.md section 10). The warning is below the least that held, rounded down.
constexpr double kPairStiffness = 24.0;
std::vector<std::string> warnings(const Scene& scene, const TermSettings& t) {
  if (static_cast<const Settings&>(t).form != Form::Pairwise) return {};
  const FluidProps& f = scene.fluid;
  const double stiffness = f.rho0 * f.c * f.c * scene.d0 / f.sigma;  // sigma > 0: the term is on
  if (stiffness >= kPairStiffness) return {};
  const Place p = scene.place_of("physics.surface_form");
  char numbers[64];  // the file's name goes outside the fixed buffer, whatever its length
  std::snprintf(numbers, sizeof numbers, "%.3g, under %.0f", stiffness, kPairStiffness);
  return {"physics.surface_form (" + p.file + ":" + std::to_string(p.line) +
          "): \"pairwise\" with rho0 c^2 d0 / sigma = " + numbers +
          ": its outer row compresses by ~sigma / (rho0 c^2 d0), and the square drop broke at its "
          "start at 17 (docs/validation.md section 10): raise fluid.c"};
}

std::unique_ptr<Term> make(const TermSettings& t, const Scene& scene, ParticleArrays& P) {
  switch (static_cast<const Settings&>(t).form) {
    case Form::Csf:
      return surface::make_csf(scene, P);
    case Form::Pairwise:
      return surface::make_pair_tension(scene, P);
    case Form::Stress:
      break;
  }
  return surface::make_paper_stress(P);
}

}  // namespace

extern const TermType kSurfaceTensionTerm{"surface_tension", "capillary", read,    off,
                                          {"surface_form"},  make,        warnings};

}  // namespace crownsph
