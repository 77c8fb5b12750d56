// Write-then-read round trip of an output frame.
#include <gtest/gtest.h>

#include <filesystem>

#include "crownsph/io/output.hpp"

using namespace crownsph;

TEST(Hdf5, FrameRoundTrip) {
  const auto dir = std::filesystem::temp_directory_path() / "crownsph_h5_roundtrip";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Frame f;
  f.time = 1.25e-3;
  f.dt = 3e-7;
  f.step = 4242;
  for (int i = 0; i < 17; ++i) {
    f.id.push_back(i);
    f.kind.push_back(static_cast<std::uint8_t>(i % 3));
    f.x.push_back(0.1 * i);
    f.y.push_back(-0.2 * i);
    f.u.push_back(1.0 / (i + 1));
    f.v.push_back(i * i);
    f.rho.push_back(1000 + i);
    f.p.push_back(-5.0 * i);
  }
  {
    OutputWriter w(dir.string(), false, "t [s]\n");
    Frame g = f;
    g.time = 0;
    w.write_frame(g);
    w.write_frame(f);
  }
  EXPECT_EQ(count_frames((dir / "particles.h5").string()), 2u);
  const Frame r = read_frame((dir / "particles.h5").string(), 1);
  EXPECT_EQ(r.time, f.time);
  EXPECT_EQ(r.dt, f.dt);
  EXPECT_EQ(r.step, f.step);
  EXPECT_EQ(r.id, f.id);
  EXPECT_EQ(r.kind, f.kind);
  EXPECT_EQ(r.x, f.x);
  EXPECT_EQ(r.y, f.y);
  EXPECT_EQ(r.u, f.u);
  EXPECT_EQ(r.v, f.v);
  EXPECT_EQ(r.rho, f.rho);
  EXPECT_EQ(r.p, f.p);
  EXPECT_TRUE(std::filesystem::exists(dir / "particles.xdmf"));
  EXPECT_THROW(read_frame((dir / "particles.h5").string(), 2), std::exception);
  std::filesystem::remove_all(dir);
}
