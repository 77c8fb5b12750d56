#pragma once
// Ghost particles: copies of fluid and wall particles that extend the state beyond the edges of
// the domain, so that a particle near an edge sees a whole neighbourhood. This module alone owns
// them: the mirror images across a symmetry plane x = 0, periodic images in x and/or y, and
// (later) an MPI halo.
//
// A ghost is a source particle and a transform: its position is the transform of the source's,
// and every field is the source's, with the sign a mirror gives it (Parity). The ghosts are chosen
// with the Verlet lists (select, every particle within `reach` of an edge) and then follow their
// sources (place, refresh) until the next rebuild, so that they, too, move continuously.
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

namespace crownsph {

struct ParticleArrays;

// How a field's value changes under the mirror x -> -x: x-components of vectors (u, n_x) and
// the off-diagonal of symmetric tensors (s_xy, tau_xy) change sign; scalars, y-components and
// diagonal terms do not. Periodic shifts change no value.
enum class Parity : std::uint8_t { Even, Odd };

struct GhostSpec {
  bool mirror_x0 = false;  // symmetry plane x = 0: the fluid is x > 0
  bool periodic_x = false, periodic_y = false;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // the periodic box [m]
  double length_x() const { return x_max - x_min; }
  double length_y() const { return y_max - y_min; }
  bool periodic(int axis) const { return axis == 0 ? periodic_x : periodic_y; }
  double length(int axis) const { return axis == 0 ? length_x() : length_y(); }
  // The image inside the periodic box of a coordinate on axis 0 (x) or 1 (y): in [min, max) on
  // a periodic axis, unchanged on the others.
  double wrap(int axis, double v) const;
};

class Ghosts {
 public:
  explicit Ghosts(const GhostSpec& spec);
  const GhostSpec& spec() const { return spec_; }
  bool any() const { return spec_.mirror_x0 || spec_.periodic_x || spec_.periodic_y; }

  // Chooses the ghosts of every particle of P (fluid and walls) that lies within `reach` of an
  // edge, appends them to P (growing its arrays when there are more than ever before), copies
  // kind and mass, and gives them their sources' state (refresh_state).
  void select(ParticleArrays& P, double reach);
  // Positions of the chosen ghosts from their sources' current positions.
  void place(ParticleArrays& P) const;
  // Copies fields from the sources to the ghosts, with the parity of each under a mirror.
  using Field = std::pair<std::vector<double>*, Parity>;
  void refresh(ParticleArrays& P, std::initializer_list<Field> fields) const;
  // The state every pass reads: positions, velocity, density, pressure, volume.
  void refresh_state(ParticleArrays& P) const;

 private:
  struct Transform {
    double shift_x, shift_y;
    bool mirror;  // x -> -x, then the shift
  };
  std::vector<Transform> transforms_;
  // Per ghost, contiguous (the refreshes run once per pass): its source, the sign a mirror gives
  // x and odd fields (+1 or -1), and its shift.
  std::vector<std::uint32_t> source_;
  std::vector<double> sign_, shift_x_, shift_y_;
  GhostSpec spec_;
};

}  // namespace crownsph
