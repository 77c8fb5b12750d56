#include "crownsph/ghosts/ghosts.hpp"

#include <cmath>

#include "crownsph/model/particles.hpp"

namespace crownsph {

// The transforms: each periodic axis gives shifts of -L, 0 and +L, and their combinations (the
// corner images of a doubly periodic box); a symmetry plane gives the mirror of each of those.
Ghosts::Ghosts(const GhostSpec& spec, const Communicator& comm) : spec_(spec), comm_(comm) {
  const double lx = spec.length_x(), ly = spec.length_y();
  for (int mirror = 0; mirror <= (spec.mirror_x0 ? 1 : 0); ++mirror)
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        if ((a != 0 && !spec.periodic_x) || (b != 0 && !spec.periodic_y)) continue;
        if (a == 0 && b == 0 && mirror == 0) continue;  // the identity
        transforms_.push_back({a * lx, b * ly, mirror == 1});
      }
}

std::size_t Ghosts::image_base(const ParticleArrays& P) const {
  return P.nf + P.nw + nh_;
}

// Every other process's box, and the own particles within halo_reach of it (or whose image is:
// the image is then made on that process); then how many each sends here, and their kind and
// mass. The state follows in refresh_state.
void Ghosts::select_halo(ParticleArrays& P, const Box& own, double r, std::vector<double>* key) {
  const std::size_t base = P.nf + P.nw, np = static_cast<std::size_t>(comm_.size());
  const std::vector<double> boxes = comm_.all_gather({own.x_min, own.x_max, own.y_min, own.y_max});
  halo_send_.assign(np, {});
  for (std::size_t q = 0; q < np; ++q) {
    if (static_cast<int>(q) == comm_.rank()) continue;
    const double* b = &boxes[4 * q];
    const Box near_q = Box{b[0], b[1], b[2], b[3]}.grown(r);
    for (std::size_t s = 0; s < base; ++s) {
      bool near = near_q.contains(P.x[s], P.y[s]);
      for (std::size_t t = 0; t < transforms_.size() && !near; ++t) {
        const Transform& T = transforms_[t];
        near = near_q.contains((T.mirror ? -P.x[s] : P.x[s]) + T.shift_x, P.y[s] + T.shift_y);
      }
      if (near) halo_send_[q].push_back(static_cast<std::uint32_t>(s));
    }
  }
  std::vector<double> counts(np);
  for (std::size_t q = 0; q < np; ++q) counts[q] = static_cast<double>(halo_send_[q].size());
  const std::vector<double> all = comm_.all_gather(counts);  // row q: what q sends to each
  halo_recv_.assign(np, 0);
  nh_ = 0;
  for (std::size_t q = 0; q < np; ++q) {
    halo_recv_[q] = static_cast<std::size_t>(all[q * np + static_cast<std::size_t>(comm_.rank())]);
    nh_ += halo_recv_[q];
  }
  halo_total_ += static_cast<double>(nh_);
  ++selections_;
  P.ng = nh_;
  if (P.size() > P.x.size()) P.resize(P.size());
  std::vector<double> kind(P.kind.size());
  for (std::size_t i = 0; i < base; ++i) kind[i] = static_cast<double>(P.kind[i]);
  if (key) {
    key->resize(P.x.size());
    exchange_halo(P, {&kind, &P.m, &P.x, &P.y, key});
  } else {
    exchange_halo(P, {&kind, &P.m, &P.x, &P.y});  // positions: the images of the halo need them
  }
  for (std::size_t k = 0; k < nh_; ++k)
    P.kind[base + k] = static_cast<Kind>(static_cast<int>(kind[base + k]));
}

// The fields of the halo particles from their processes, all fields in one message per pair.
void Ghosts::exchange_halo(ParticleArrays& P,
                           const std::vector<std::vector<double>*>& fields) const {
  if (comm_.alone()) return;
  const std::size_t np = halo_send_.size(), nfield = fields.size();
  send_buf_.resize(np);
  recv_buf_.resize(np);
  for (std::size_t q = 0; q < np; ++q) {
    auto& out = send_buf_[q];
    out.resize(halo_send_[q].size() * nfield);
    std::size_t k = 0;
    for (const std::vector<double>* f : fields)
      for (std::uint32_t s : halo_send_[q]) out[k++] = (*f)[s];
    recv_buf_[q].resize(halo_recv_[q] * nfield);
  }
  comm_.exchange(send_buf_, recv_buf_);
  std::size_t at = P.nf + P.nw;  // the halo's slots: by sending process
  for (std::size_t q = 0; q < np; ++q) {
    const std::size_t n = halo_recv_[q];
    std::size_t k = 0;
    for (std::vector<double>* f : fields)
      for (std::size_t i = 0; i < n; ++i) (*f)[at + i] = recv_buf_[q][k++];
    at += n;
  }
}

void Ghosts::select(ParticleArrays& P, double reach, const Box& own, double halo_reach,
                    std::vector<double>* key, double period) {
  if (!comm_.alone()) select_halo(P, own, halo_reach, key);
  const std::size_t base = image_base(P);
  source_.clear();
  transform_of_.clear();
  sign_.clear();
  shift_x_.clear();
  shift_y_.clear();
  // A ghost is needed where its position lies within `reach` of the box the particles fill: x > 0
  // with a symmetry plane, the periodic interval on a periodic axis.
  auto near = [&](double x, double y) {
    if (spec_.mirror_x0 && x < -reach) return false;
    if (spec_.periodic_x && (x < spec_.x_min - reach || x >= spec_.x_max + reach)) return false;
    if (spec_.periodic_y && (y < spec_.y_min - reach || y >= spec_.y_max + reach)) return false;
    return true;
  };
  for (std::size_t t = 0; t < transforms_.size(); ++t) {
    const Transform& T = transforms_[t];
    for (std::size_t s = 0; s < base; ++s) {
      const double x = (T.mirror ? -P.x[s] : P.x[s]) + T.shift_x, y = P.y[s] + T.shift_y;
      if (near(x, y)) {
        source_.push_back(static_cast<std::uint32_t>(s));
        transform_of_.push_back(static_cast<double>(t));
        sign_.push_back(T.mirror ? -1.0 : 1.0);
        shift_x_.push_back(T.shift_x);
        shift_y_.push_back(T.shift_y);
      }
    }
  }
  P.ng = nh_ + source_.size();
  if (P.size() > P.x.size()) P.resize(P.size());
  for (std::size_t g = 0; g < source_.size(); ++g) {
    P.kind[base + g] = P.kind[source_[g]];
    P.m[base + g] = P.m[source_[g]];
  }
  if (key) {
    key->resize(P.x.size());
    for (std::size_t g = 0; g < source_.size(); ++g)
      (*key)[base + g] = period * (1.0 + transform_of_[g]) + (*key)[source_[g]];
  }
  refresh_state(P);
}

void Ghosts::place(ParticleArrays& P) const {
  const std::size_t base = image_base(P);
  for (std::size_t g = 0; g < source_.size(); ++g) {
    const std::size_t s = source_[g];
    P.x[base + g] = sign_[g] * P.x[s] + shift_x_[g];
    P.y[base + g] = P.y[s] + shift_y_[g];
  }
}

void Ghosts::refresh(ParticleArrays& P, std::initializer_list<Field> fields) const {
  if (!comm_.alone()) {
    // The halo first: the images of its particles copy from it.
    std::vector<std::vector<double>*> f;
    for (const auto& [field, parity] : fields) f.push_back(field);
    exchange_halo(P, f);
  }
  refresh_images(P, fields);
}

void Ghosts::refresh_images(ParticleArrays& P, std::initializer_list<Field> fields) const {
  const std::size_t base = image_base(P);
  for (const auto& [field, parity] : fields) {
    double* f = field->data();
    const std::size_t n = source_.size();
    if (parity == Parity::Odd)
      for (std::size_t g = 0; g < n; ++g) f[base + g] = sign_[g] * f[source_[g]];
    else
      for (std::size_t g = 0; g < n; ++g) f[base + g] = f[source_[g]];
  }
}

void Ghosts::refresh_state(ParticleArrays& P) const {
  exchange_halo(P, {&P.x, &P.y, &P.u, &P.v, &P.rho, &P.p, &P.vol});
  if (spec_.axisymmetric) exchange_halo(P, {&P.m});  // a ring's planar mass follows its radius
  if (source_.empty()) return;
  place(P);
  refresh_images(P, {{&P.u, Parity::Odd},
                     {&P.v, Parity::Even},
                     {&P.rho, Parity::Even},
                     {&P.p, Parity::Even},
                     {&P.vol, Parity::Even}});
  if (spec_.axisymmetric) refresh_images(P, {{&P.m, Parity::Even}});
}

double GhostSpec::wrap(int axis, double v) const {
  if (!periodic(axis)) return v;
  const double lo = axis == 0 ? x_min : y_min, hi = axis == 0 ? x_max : y_max, l = hi - lo;
  const double w = v - l * std::floor((v - lo) / l);
  return w >= hi ? w - l : w;  // rounding can land exactly on the upper side
}

}  // namespace crownsph
