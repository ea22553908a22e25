// Command-line parsing shared by the drivers: parse, and answer --help or a usage error.
#pragma once

#include <boost/program_options.hpp>
#include <iostream>
#include <optional>

#include "support/AppSupport.h"

namespace dysmal {

// Parses argv into vm. Returns an exit code when the program should stop now (--help, or a
// usage error, which is printed with the options), nothing when it should go on.
inline std::optional<int> parse_command_line(
    const boost::program_options::options_description& opts, int argc, char** argv,
    boost::program_options::variables_map& vm) {
  namespace po = boost::program_options;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "error: " << e.what() << "\n" << opts << "\n";
    return int(kBadConfig);
  }
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return int(kOk);
  }
  return std::nullopt;
}

}  // namespace dysmal
