#pragma once
// A run's output folder: particles.h5 (one group per frame), particles.xdmf (ParaView time
// series), diagnostics.csv (one row per frame) and summary.json. Each frame is flushed to disk
// as it is written, so a run that stops early leaves every earlier frame readable.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "crownsph/io/hdf5.hpp"

namespace crownsph {

// One output frame: fluid particles first, then walls. Units: m, m/s, kg/m^3, Pa.
struct Frame {
  double time = 0, dt = 0;
  std::int64_t step = 0;
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> kind;  // 0 fluid, 1 wall R, 2 wall I
  std::vector<double> x, y, u, v, rho, p;
  std::size_t size() const { return x.size(); }
};

struct DiagnosticsRow {
  double t, dt;
  long step;
  std::size_t n_fluid;
  double mass, kinetic, potential, max_density_dev;
  std::size_t past_walls;
  double wall_time;
};

class OutputWriter {
 public:
  explicit OutputWriter(const std::string& dir);
  void write_frame(const Frame& f);
  void write_diagnostics(const DiagnosticsRow& row);
  // Root attributes describing the run (d0, h, symmetry plane, ...), for readers of the file.
  void attribute(const std::string& name, double value);
  const std::string& dir() const { return dir_; }
  std::size_t frames() const { return times_.size(); }

 private:
  void write_xdmf() const;
  std::string dir_;
  h5::Handle file_;
  std::ofstream csv_;
  std::vector<double> times_;
  std::vector<std::size_t> sizes_;
};

// Reads frame `index` (0-based, in time order) of a particles.h5. Throws SystemError.
Frame read_frame(const std::string& path, std::size_t index);
std::size_t count_frames(const std::string& path);

// Writes `text` to `path` through a temporary file and a rename, so it is never torn.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace crownsph
