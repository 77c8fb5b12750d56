#pragma once
// Progress display: a bar on a terminal, a plain line every few seconds otherwise.
#include <string>

#include "crownsph/run/simulation.hpp"

namespace crownsph::cli {

class ProgressDisplay {
 public:
  ProgressDisplay();
  void update(const Progress& p);
  void finish();
  // A one-line note on stderr that does not tear the bar (it is redrawn at the next update).
  void note(const std::string& msg);

 private:
  bool tty_;
  double last_print_ = -1e9;
  bool printed_ = false;
  bool started_ = false;
  Progress start_{};
};

}  // namespace crownsph::cli
