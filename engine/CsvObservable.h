// The base of an observable that writes one CSV time series (docs/adding-a-module.md): it reads
// "every" and "file" (default "<what>.csv", a plain name inside the output directory), names the
// file in `files` for the loader's checks, opens it with its provenance line when the run has an
// output directory, and flushes it when the run finishes. A subclass gives the columns and rows.
#pragma once

#include <string>
#include <vector>

#include "engine/Module.h"
#include "engine/Output.h"

namespace dysmal {

class CsvObservable : public Observable {
 public:
  // Closed at the run's end: a compressed series gets its end-of-stream marker here, not only
  // when the process ends (a simulation driven from Python outlives its run).
  void finish(const Simulation&) override { csv_.close(); }

 protected:
  CsvObservable(Params& p, const std::string& what, long long default_every = 100) : what_(what) {
    every = p.integer("every", default_every, Bound::at_least(1));
    file_ = p.file_name("file", what + ".csv");
    files = {file_};
  }
  // Opens the file with its columns; nothing without an output directory (dir empty).
  void open_csv(const std::string& dir, const std::string& hash,
                const std::vector<std::string>& columns) {
    if (!dir.empty()) csv_.open(dir + "/" + file_, what_, hash, columns);
  }
  CsvWriter csv_;  // rows: csv_.row({...}) while csv_.is_open()

 private:
  std::string what_, file_;
};

}  // namespace dysmal
