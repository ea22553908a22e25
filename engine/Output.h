// Run outputs: the output directory (never silently overwritten), CSV files with a provenance
// header, and the node state as JSON (written atomically, read back exactly).
#pragma once

#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "engine/Params.h"
#include "engine/State.h"

namespace dysmal {

// Makes dir ready for a run. A directory that exists and is not empty is an error unless
// overwrite is set (then its files are left and replaced one by one).
void prepare_output_dir(const std::string& dir, bool overwrite);

// 64-bit FNV-1a of text, as 16 hex digits: the pipeline hash written into every output header.
std::string fnv1a_hex(const std::string& text);

// A CSV file: first line "# dysmal <what> pipeline_hash=<hash>", then the column header.
class CsvWriter {
 public:
  // When set (a resumed run), open() appends to an existing file instead of replacing it.
  static void set_append_existing(bool append);
  CsvWriter();
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;  // registered by address (flush_all)
  CsvWriter& operator=(const CsvWriter&) = delete;
  // Flushes every open CSV of the process: the shear driver calls it before each checkpoint, so
  // that the files hold at least every row up to the checkpoint (resume trims the rest).
  static void flush_all();
  void open(const std::string& path, const std::string& what, const std::string& hash,
            const std::vector<std::string>& columns);
  bool is_open() const { return out_.is_open(); }
  void row(const std::vector<double>& values);
  void flush() { out_.flush(); }

 private:
  std::ofstream out_;
  std::size_t columns_ = 0;
};

// Whole state (nodes, bubbles, walls, box, time) as JSON with round-trip precision.
// with_dynamics adds forces and masses, so that a resumed run continues bit for bit.
json state_to_json(const State& s, bool with_dynamics = false);
// Rebuilds nodes, bubbles, walls and time from state_to_json's output into s (box and materials
// are taken from the pipeline). Wall velocities are restored only with wall_motion (a resumed
// run); a new run from a saved state keeps the pipeline's. Throws ConfigError naming path.
void state_from_json(const json& j, State& s, const std::string& path, bool wall_motion = true);
// Writes text to path through a temporary file and a rename, so a reader never sees half a file.
void write_file_atomic(const std::string& path, const std::string& text);
void write_state_file(const State& s, const std::string& path);
// Keeps the header lines of a CSV file and the rows for which keep(first column) is true.
void filter_csv_rows(const std::string& path, const std::function<bool(double)>& keep);

}  // namespace dysmal
