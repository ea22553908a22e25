// Parameters that two modules share (the films' k_e, d_e, d_int and viscosity, read by
// segment_contact and by wall_contact): the loader says on stderr where they disagree.
#include <doctest/doctest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>

#include "Helpers.h"

using namespace dysmal;

namespace {
// What loading `config` logged (the default logger's output while it loads).
std::string log_of_loading(const json& config) {
  std::ostringstream text;
  auto previous = spdlog::default_logger();
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(text);
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink));
  try {
    testing::load(config);
  } catch (...) {
    spdlog::set_default_logger(previous);
    throw;
  }
  spdlog::set_default_logger(previous);
  return text.str();
}

json walled_bubble() {
  json c = testing::single_bubble(24, 1e-3);
  c["scene"]["box"] = testing::tiny_box();
  c["scene"]["bubbles"][0]["center"] = {4e-3, 3e-3};
  c["forces"] = testing::foam_forces();
  return c;
}
}  // namespace

TEST_CASE("shared film parameters: a wall film k_e other than the bubbles' is named on stderr") {
  // Both at their defaults, and both set alike: nothing said.
  CHECK(log_of_loading(walled_bubble()).find("share the film") == std::string::npos);
  json alike = walled_bubble();
  alike["forces"][2]["k_e"] = 1e4, alike["forces"][3]["k_e"] = 1e4;
  CHECK(log_of_loading(alike).find("share the film") == std::string::npos);

  // A --set on one module's k_e only (what the presets avoid by setting both).
  json one = walled_bubble();
  one["forces"][2]["k_e"] = 1e4;
  const std::string said = log_of_loading(one);
  CAPTURE(said);
  CHECK(said.find("forces[3].k_e = 100000 Pa but forces[2].k_e = 10000 Pa") != std::string::npos);
  CHECK(said.find("film k_e") != std::string::npos);
  CHECK(said.find("film d_e") == std::string::npos);  // the others agree

  // The viscosity, whose default is the materials' one.
  json visc = walled_bubble();
  visc["forces"][3]["viscosity"] = 0.0;
  CHECK(log_of_loading(visc).find("forces[3].viscosity = 0 Pa s") != std::string::npos);
}
