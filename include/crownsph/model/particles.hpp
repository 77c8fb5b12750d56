#pragma once
// Everything one evaluation of f(t, y) sees, structure of arrays: fluid particles [0, nf),
// wall particles [nf, nf + nw), ghosts (mirror and periodic images, ghosts.hpp) [nf + nw, n).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "crownsph/kernel/kernel.hpp"
#include "crownsph/layout/layout.hpp"

namespace crownsph {

struct ParticleArrays {
  std::size_t nf = 0, nw = 0, ng = 0;
  std::vector<double> x, y, u, v, rho, p, m, vol;  // vol = m / rho
  std::vector<Kind> kind;
  std::vector<double> inv_rho2, p_rho2;  // 1 / rho^2 and p / rho^2, per particle for (8)
  // The stress S in the momentum equation (8) besides the pressure: the sum of the stress terms'
  // tensors (viscous tau, surface phi (7)); read by the pair loop only when a term adds to it.
  std::vector<double> sxx, sxy, syy;
  // Axisymmetric scenes only (sized then): the hoop component S_theta,theta of the same terms,
  // which the model's hoop pass reads (model/geometry.hpp).
  bool axisymmetric = false;
  std::vector<double> stt;
  std::size_t size() const { return nf + nw + ng; }
  std::size_t targets() const { return nf + nw; }  // particles that own a neighbour list

  // Per-particle arrays a term owns (term.hpp), sized with the others.
  using FieldId = std::size_t;
  FieldId add_field(const std::string& name) {
    fields_.emplace_back(x.size(), 0.0);  // as long as the others
    field_names_.push_back(name);
    return fields_.size() - 1;
  }
  std::vector<double>& field(FieldId id) { return fields_[id]; }
  const std::vector<double>& field(FieldId id) const { return fields_[id]; }
  const std::vector<std::string>& field_names() const { return field_names_; }
  // Arrays of doubles per particle, the terms' included (for memory estimates).
  std::size_t arrays() const { return kCoreArrays + fields_.size(); }

  // Room for n particles in every array (new entries zero, Kind::Fluid).
  void resize(std::size_t n) {
    for (auto* a : core()) a->resize(n, 0.0);
    for (auto& f : fields_) f.resize(n, 0.0);
    if (axisymmetric) stt.resize(n, 0.0);
    kind.resize(n, Kind::Fluid);
  }

 private:
  // The model's own arrays of doubles (the terms' are fields_).
  static constexpr std::size_t kCoreArrays = 13;
  std::array<std::vector<double>*, kCoreArrays> core() {
    return {&x, &y, &u, &v, &rho, &p, &m, &vol, &inv_rho2, &p_rho2, &sxx, &sxy, &syy};
  }

  std::vector<std::vector<double>> fields_;
  std::vector<std::string> field_names_;
};

// The physical constants of the model itself (MODEL.md section 2), from the Scene; each term's
// own parameters are its settings (term.hpp).
struct ModelParams {
  double rho0, c, mu, sigma, gravity, gravity_x;  // body force (gravity_x, gravity) [m/s^2]
  double h, d0;
  WallLines walls;  // the wall lines [m] (absent walls at +-infinity)
  bool pressure, gravity_on;
  KernelKind kernel;  // resolution.kernel
  bool axisymmetric;  // domain.geometry: x is the radius, each particle a ring
  double p_of_rho(double rho) const { return c * c * (rho - rho0); }  // (1)
  double rho_of_p(double p) const { return rho0 + p / (c * c); }      // inverse of (1)
};

}  // namespace crownsph
