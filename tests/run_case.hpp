#pragma once
// Test helper: run a scene of cases/ (with overrides) into a fresh temporary folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "crownsph/io/output.hpp"
#include "crownsph/run/simulation.hpp"

namespace crownsph::testing {

struct CaseRun {
  Scene scene;
  RunResult result;
  std::string dir;
  std::vector<Frame> frames;
  long step_log_rows = -1;  // rows of steps.csv (without the header), -1 without a log
  long step_log_limited = 0, step_log_rejected = 0;  // column sums of steps.csv
  std::vector<std::vector<double>> probe_rows;       // probes.csv: t [s], then each probe [Pa]
};

// The rows of a CSV file of numbers with one header line.
inline std::vector<std::vector<double>> csv_rows(const std::string& path, int header_lines = 1) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  std::string line;
  for (int k = 0; k < header_lines; ++k) std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> r;
    for (std::size_t at = 0; at <= line.size();) {
      const std::size_t comma = std::min(line.find(',', at), line.size());
      r.push_back(std::stod(line.substr(at, comma - at)));
      at = comma + 1;
    }
    rows.push_back(r);
  }
  return rows;
}

inline std::string case_path(const std::string& name) {
  return std::string(CROWNSPH_SOURCE_DIR) + "/cases/" + name + ".toml";
}

inline CaseRun run_case(const std::string& name, const std::vector<std::string>& overrides) {
  CaseRun c;
  c.scene = load_scene(case_path(name), overrides);
  // One folder per test and process: ctest runs tests in parallel.
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  c.dir = (std::filesystem::temp_directory_path() /
           ("crownsph_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + name +
            "_" + std::to_string(::getpid())))
              .string();
  std::filesystem::remove_all(c.dir);
  std::filesystem::create_directories(c.dir);
  Simulation sim(c.scene);
  RunOptions opt;
  opt.out_dir = c.dir;
  c.result = sim.run(opt);
  const std::string h5 = c.dir + "/particles.h5";
  for (std::size_t k = 0, n = count_frames(h5); k < n; ++k) c.frames.push_back(read_frame(h5, k));
  if (std::ifstream log(c.dir + "/steps.csv"); log) {
    std::string line;
    for (c.step_log_rows = -1; std::getline(log, line); ++c.step_log_rows) {
      if (c.step_log_rows < 0) continue;  // header
      // t, dt, error estimate, stability_limited, rejected_before
      const auto last = line.rfind(','), prev = line.rfind(',', last - 1);
      c.step_log_limited += std::stol(line.substr(prev + 1, last - prev - 1));
      c.step_log_rejected += std::stol(line.substr(last + 1));
    }
  }
  if (!c.scene.probes.empty()) c.probe_rows = csv_rows(c.dir + "/probes.csv");
  std::filesystem::remove_all(c.dir);
  return c;
}

// Fluid particles of a frame satisfying pred(i).
template <class F>
std::vector<std::size_t> fluid_where(const Frame& f, F&& pred) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.kind[i] == 0 && pred(i)) out.push_back(i);
  return out;
}

}  // namespace crownsph::testing
