#pragma once
// A run's output folder: particles.h5 (one group per frame), particles.xdmf (ParaView time
// series), diagnostics.csv (one row per frame, as the diagnostics format it: diagnostics.hpp)
// and summary.json. Each frame is flushed to disk
// as it is written, so a run that stops early leaves every earlier frame readable.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "crownsph/io/file.hpp"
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

// Crash-safe layout: every frame is its own file frames/NNNNNN.h5, written under a temporary
// name and renamed when complete; particles.h5 holds the run's attributes and external links
// /frames/NNNNNN to those files, and is itself replaced atomically after each frame. A kill at
// any moment leaves particles.h5 and every frame it names readable.
class OutputWriter {
 public:
  // append = false: a new output in `dir`; append = true: continue after the frames that are
  // already there (resume), dropping torn temporary files.
  // `diagnostics_header`: diagnostics.csv's first line, written by a new output.
  OutputWriter(const std::string& dir, bool append, const std::string& diagnostics_header);
  void write_frame(const Frame& f);
  // One row of diagnostics.csv, appended whole (a complete line, ending in a newline).
  void write_diagnostics(const std::string& row);
  // Root attributes of particles.h5 describing the run (d0, h, symmetry plane, ...).
  void attribute(const std::string& name, double value);
  const std::string& dir() const { return dir_; }
  std::size_t frames() const { return times_.size(); }

 private:
  void write_master() const;
  void write_xdmf() const;
  std::string dir_;
  AppendFile csv_;
  std::vector<std::pair<std::string, double>> attributes_;
  std::vector<double> times_;
  std::vector<std::size_t> sizes_;
};

// The frames of an output folder (or of its particles.h5): how many complete ones, and one by
// index (0-based, in time order). Throw SystemError for a folder or file that is not a
// crownsph output.
std::size_t count_frames(const std::string& path);
Frame read_frame(const std::string& path, std::size_t index);
// The time of a frame [s], without reading its particles.
double frame_time(const std::string& path, std::size_t index);

}  // namespace crownsph
