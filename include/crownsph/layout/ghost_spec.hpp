#pragma once
// Which ghosts a domain has (the layout holds it; ghosts/ghosts.hpp makes them): a symmetry plane x
// = 0 and the periodic box. A layout holds one; it needs no communicator.

namespace crownsph {

struct GhostSpec {
  bool mirror_x0 = false;     // symmetry plane x = 0: the fluid is x > 0
  bool axisymmetric = false;  // x is the radius (geometry.hpp)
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

}  // namespace crownsph
