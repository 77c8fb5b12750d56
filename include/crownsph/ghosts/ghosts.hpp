#pragma once
// Ghost particles: copies of fluid and wall particles that extend the state beyond the edges of
// the domain, so that a particle near an edge sees a whole neighbourhood. This module alone owns
// them: the mirror images across a symmetry plane x = 0, periodic images in x and/or y, and the
// halo of a run split over processes (MPI): copies of other processes' particles near this one's.
//
// A ghost is a source particle and a transform: its position is the transform of the source's,
// and every field is the source's, with the sign a mirror gives it (Parity). The ghosts are chosen
// with the Verlet lists (select, every particle within `reach` of an edge) and then follow their
// sources (place, refresh) until the next rebuild, so that they, too, move continuously.
//
// A halo particle's source is on another process: the same refreshes bring its fields over
// (Communicator::exchange), then the images are made of the own and the halo particles alike.
// P's ghost slots hold the halo first, by sending process, then the images.
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

#include "crownsph/box.hpp"
#include "crownsph/layout/ghost_spec.hpp"
#include "crownsph/parallel/communicator.hpp"

namespace crownsph {

struct ParticleArrays;

// How a field's value changes under the mirror x -> -x: x-components of vectors (u, n_x) and
// the off-diagonal of symmetric tensors (s_xy, tau_xy) change sign; scalars, y-components and
// diagonal terms do not. Periodic shifts change no value.
enum class Parity : std::uint8_t { Even, Odd };

class Ghosts {
 public:
  explicit Ghosts(const GhostSpec& spec, const Communicator& comm = {});
  const GhostSpec& spec() const { return spec_; }
  bool any() const { return spec_.mirror_x0 || spec_.periodic_x || spec_.periodic_y; }

  // Collective over the processes. Chooses the halo, every other process's particle (or an image
  // of it) within `halo_reach` of `own` (the box of the points whose neighbourhoods this process
  // evaluates: its particles and wall probes), then the images of every particle of P (own and
  // halo, fluid and walls) within `reach` of an edge; appends them to P (growing its arrays when
  // there are more than ever before), copies kind and mass, and gives them their sources' state.
  // `key` (sized with P): the particles' global order, which the halo brings along and images
  // extend (image t of source s: period (1 + t) + key[s], after every particle, as on one
  // process, where the images follow the particles by transform, then by source).
  void select(ParticleArrays& P, double reach, const Box& own = {}, double halo_reach = 0,
              std::vector<double>* key = nullptr, double period = 0);
  std::size_t halo_size() const { return nh_; }
  // The mean halo over the selections so far (docs/performance.md).
  double mean_halo() const { return selections_ ? halo_total_ / selections_ : 0.0; }
  // Positions of the chosen ghosts from their sources' current positions.
  void place(ParticleArrays& P) const;
  // Copies fields from the sources to the ghosts, with the parity of each under a mirror.
  // Collective (the halo's values come from their processes).
  using Field = std::pair<std::vector<double>*, Parity>;
  void refresh(ParticleArrays& P, std::initializer_list<Field> fields) const;
  // The state every pass reads: positions, velocity, density, pressure, volume. Collective.
  void refresh_state(ParticleArrays& P) const;

 private:
  void select_halo(ParticleArrays& P, const Box& own, double halo_reach, std::vector<double>* key);
  void exchange_halo(ParticleArrays& P, const std::vector<std::vector<double>*>& fields) const;
  void refresh_images(ParticleArrays& P, std::initializer_list<Field> fields) const;
  std::size_t image_base(const ParticleArrays& P) const;

  struct Transform {
    double shift_x, shift_y;
    bool mirror;  // x -> -x, then the shift
  };
  std::vector<Transform> transforms_;
  // Per ghost, contiguous (the refreshes run once per pass): its source, the sign a mirror gives
  // x and odd fields (+1 or -1), and its shift.
  std::vector<std::uint32_t> source_;
  std::vector<double> sign_, shift_x_, shift_y_;
  std::vector<double> transform_of_;  // per image: its transform's number (for the keys)
  GhostSpec spec_;
  // The halo: per process, the own particles it is sent and how many of its particles arrive.
  Communicator comm_;
  std::vector<std::vector<std::uint32_t>> halo_send_;
  std::vector<std::size_t> halo_recv_;
  std::size_t nh_ = 0;
  double halo_total_ = 0, selections_ = 0;
  mutable std::vector<std::vector<double>> send_buf_, recv_buf_;
};

}  // namespace crownsph
