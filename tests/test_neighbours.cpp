// Cell list and neighbour lists against a brute-force search.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "crownsph/neighbours/neighbours.hpp"

using namespace crownsph;

namespace {

std::set<std::pair<std::uint32_t, std::uint32_t>> brute(const std::vector<double>& x,
                                                        const std::vector<double>& y, double reach,
                                                        const Box& box) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::uint32_t i = 0; i < x.size(); ++i) {
    if (!box.contains(x[i], y[i])) continue;
    for (std::uint32_t j = 0; j < x.size(); ++j) {
      if (!box.contains(x[j], y[j])) continue;
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      if (dx * dx + dy * dy < reach * reach) s.insert({i, j});
    }
  }
  return s;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> listed(const NeighbourList& nl,
                                                         const std::vector<double>& x,
                                                         const std::vector<double>& y,
                                                         const Box& box) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::uint32_t i = 0; i < nl.first.size(); ++i) {
    if (!box.contains(x[i], y[i])) continue;
    for (auto q = nl.first[i]; q < nl.last[i]; ++q) s.insert({i, nl.j[q]});
  }
  return s;
}

}  // namespace

TEST(Neighbours, RandomSetMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.2, 1.2);
  std::vector<double> x(1500), y(1500);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = U(rng), y[i] = U(rng);
  const Kernel k(0.02, KernelKind::cubic_spline);
  const Box box{0, 1, 0, 1};     // some particles lie outside: counted, never listed
  for (int split : {1, 2, 3}) {  // cells of 2h, h, 2h/3
    CellList cl;
    cl.build(x.data(), y.data(), x.size(), box, k.support(), split);
    std::size_t out = 0;
    for (std::size_t i = 0; i < x.size(); ++i) out += !box.contains(x[i], y[i]);
    EXPECT_EQ(cl.outside(), out);
    EXPECT_GT(out, 0u);
    NeighbourList nl;
    build_neighbours(cl, k, x.data(), y.data(), x.size(), nl);
    EXPECT_EQ(listed(nl, x, y, box), brute(x, y, k.support(), box)) << "split " << split;
    std::size_t total = 0;  // the pair count covers every target, inside the box or not
    for (std::size_t i = 0; i < x.size(); ++i) total += nl.count(i);
    EXPECT_EQ(nl.pairs(), total) << "split " << split;
  }
}

TEST(Neighbours, LatticeAtExactlyTwoH) {
  // d0 = 1, h = 1.5: 2h = 3 exactly, and lattice distances 3 are exact in floating point.
  // A pair at exactly 2h has W = 0 and is left out by both searches.
  std::vector<double> x, y;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) x.push_back(i), y.push_back(j);
  const Kernel k(1.5, KernelKind::cubic_spline);
  const Box box{-1, 13, -1, 13};
  CellList cl;
  cl.build(x.data(), y.data(), x.size(), box, k.support());
  NeighbourList nl;
  build_neighbours(cl, k, x.data(), y.data(), x.size(), nl);
  EXPECT_EQ(listed(nl, x, y, box), brute(x, y, k.support(), box));
  // Interior particle (5,5): offsets with i^2 + j^2 < 9 -> 1 + 4 + 4 + 4 + 8 + 4 = 25 (self
  // included; the four at distance exactly 3 are out).
  const std::uint32_t c = 5 * 12 + 5;
  EXPECT_EQ(nl.count(c), 25u);
}

TEST(Neighbours, NonFiniteAndFarParticlesAreCountedNotRead) {
  std::vector<double> x{0.5, NAN, 1e300, 0.51}, y{0.5, 0.5, 0.5, 0.5};
  const Kernel k(0.05, KernelKind::cubic_spline);
  CellList cl;
  cl.build(x.data(), y.data(), x.size(), Box{0, 1, 0, 1}, k.support());
  EXPECT_EQ(cl.outside(), 2u);
  NeighbourList nl;
  build_neighbours(cl, k, x.data(), y.data(), x.size(), nl);
  EXPECT_EQ(nl.count(0), 2u);  // itself and particle 3
  EXPECT_EQ(nl.count(1), 0u);  // NaN particle: nothing
  EXPECT_EQ(nl.count(2), 0u);
}

TEST(Neighbours, CrowdedSpotMatchesBruteForce) {
  // 700 particles inside one cell, 300 spread around: lists complete where the per-thread
  // room (bounded by candidate counts) is dominated by one crowded spot.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Kernel k(0.02, KernelKind::cubic_spline);
  std::vector<double> x, y;
  for (int i = 0; i < 700; ++i) x.push_back(0.5 + 0.01 * U(rng)), y.push_back(0.5 + 0.01 * U(rng));
  for (int i = 0; i < 300; ++i) x.push_back(U(rng)), y.push_back(U(rng));
  const Box box{0, 1, 0, 1};
  CellList cl;
  cl.build(x.data(), y.data(), x.size(), box, k.support(), 2);
  NeighbourList nl;
  build_neighbours(cl, k, x.data(), y.data(), x.size(), nl);
  EXPECT_GE(nl.count(0), 700u);
  EXPECT_EQ(listed(nl, x, y, box), brute(x, y, k.support(), box));
}

TEST(Neighbours, CandidateListsStayCompleteWithinHalfTheSkin) {
  // Candidates within 2h + skin at the build; after every particle moves by less than skin / 2
  // the filtered lists are exactly the pairs within 2h, each target's in index order.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0), D(-1.0, 1.0);
  const Kernel k(0.02, KernelKind::cubic_spline);
  const double skin = 0.3 * k.h();
  std::vector<double> x(2000), y(2000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = U(rng), y[i] = U(rng);
  const Box box{-0.1, 1.1, -0.1, 1.1};
  CellList cl;
  cl.build(x.data(), y.data(), x.size(), box, k.support() + skin, 2);
  CandidateLists cand;
  cand.build(cl, x.data(), y.data(), x.size(), k.support() + skin);
  for (std::size_t i = 0; i < x.size(); ++i) {  // |move| <= skin / 2
    const double a = 3.14159 * D(rng), r = 0.5 * skin * U(rng);
    x[i] += r * std::cos(a);
    y[i] += r * std::sin(a);
  }
  NeighbourList nl;
  cand.filter(k, x.data(), y.data(), x.data(), y.data(), nl);
  EXPECT_EQ(listed(nl, x, y, box), brute(x, y, k.support(), box));
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_TRUE(std::is_sorted(nl.j.begin() + nl.first[i], nl.j.begin() + nl.last[i]));
  // The same values as the cell-list search at the new positions.
  CellList fresh_cells;
  fresh_cells.build(x.data(), y.data(), x.size(), box, k.support(), 2);
  NeighbourList fresh;
  build_neighbours(fresh_cells, k, x.data(), y.data(), x.size(), fresh);
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::map<std::uint32_t, std::pair<double, double>> a, b;
    for (auto q = nl.first[i]; q < nl.last[i]; ++q) a[nl.j[q]] = {nl.w[q], nl.f[q]};
    for (auto q = fresh.first[i]; q < fresh.last[i]; ++q) b[fresh.j[q]] = {fresh.w[q], fresh.f[q]};
    ASSERT_EQ(a, b) << "target " << i;
  }
}
