// Helpers of the shear driver's end-to-end tests (test_shear_run.cc, test_shear_resume.cc): a
// tiny sweep's pipeline, its config file, and readers of the CSVs it writes.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/Helpers.h"

namespace dysmal::testing::shear_run {
inline std::string shear_exe() {
  return std::string(DYSMAL_SHEAR_PATH);
}

inline json tiny_sweep() {
  return {
      {"scene",
       {{"box", tiny_box()},
        {"foam", {{"count", 12}, {"packing_fraction", 0.85}, {"nodes", 24}, {"seed", 3}}}}},
      {"forces", foam_forces()},
      {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
      {"protocol",
       {{"rates", {20.0, 5.0}}, {"hold", 0.004}, {"transient", 0.25}, {"checkpoint_every", 0.001}}},
      {"foam_relaxation", {{"ramp", 0.01}, {"settle", 0.05}}},
      {"observables",
       {{{"type", "wall_stress"}, {"every", 50}},
        {{"type", "velocity_profile"}, {"every", 50}, {"bins", 6}},
        {{"type", "deformation"}, {"every", 50}},
        {{"type", "snapshots"}, {"every", 2000}}}}};
}

inline std::string write_config(const std::string& dir, const json& c) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/tiny.json";
  std::ofstream(path) << c.dump(1);
  return path;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

// The hold_end_time column of a summary.csv, one value per rate.
inline std::vector<double> hold_ends(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const auto columns = split_csv(line);
  const auto end = std::find(columns.begin(), columns.end(), "hold_end_time") - columns.begin();
  std::vector<double> ends;
  while (std::getline(in, line)) ends.push_back(std::stod(split_csv(line).at(end)));
  return ends;
}

inline std::string header_of(
    const std::string& path) {  // the column line after the provenance line
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  return line;
}
}  // namespace dysmal::testing::shear_run
