#pragma once
// Differences between two runs of the same particles (crownsph diff): per-field RMS and
// maximum of the fluid state, normalised (positions by d0, velocities by the reference speed
// U, densities by rho0).
#include <string>

#include "crownsph/io/output.hpp"

namespace crownsph {

struct FieldDiff {
  double rms = 0, max = 0;
};

struct StateDiff {
  double time_a = 0, time_b = 0;
  std::size_t fluid = 0;
  FieldDiff position, velocity, density;            // |dr|/d0, |du|/U, |drho|/rho0
  double peak_pressure_a = 0, peak_pressure_b = 0;  // max fluid p [Pa]
};

// Compares two frames with the same particles; scales from the first run's particles.h5.
// period_x, period_y [m]: a periodic box's lengths (0: not periodic), across which positions
// differ by their nearest image (a particle on a periodic side may be written at either).
// Throws SystemError when the frames do not hold the same fluid particles.
StateDiff diff_frames(const Frame& a, const Frame& b, double d0, double U, double rho0,
                      double period_x = 0, double period_y = 0);

// The frame of an output folder at time t [s] (the nearest frame; t < 0: the last one).
std::size_t frame_near(const std::string& dir, double t);

// A root attribute of a run's particles.h5 (`fallback` where it has none, if given).
double run_attribute(const std::string& dir, const std::string& name);
double run_attribute(const std::string& dir, const std::string& name, double fallback);

}  // namespace crownsph
