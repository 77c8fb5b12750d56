#pragma once
// An axis-aligned box [m]: the domain, the cell list's box, a process's extent (ghosts.hpp).

namespace crownsph {

struct Box {
  double x_min, x_max, y_min, y_max;
  bool contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
  // The box grown by r on every side.
  Box grown(double r) const { return {x_min - r, x_max + r, y_min - r, y_max + r}; }
};

}  // namespace crownsph
