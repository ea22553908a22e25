// Run outputs: the output directory (never silently overwritten), CSV files with a provenance
// header, and the node state as JSON (written atomically, read back exactly).
#pragma once

#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "engine/Params.h"
#include "engine/State.h"

namespace dysmal {

// Makes dir ready for a run. A directory that exists and is not empty is an error unless
// overwrite is set (then its files are left and replaced one by one).
// Every run holds an exclusive lock on its folder (an flock on DIR/.dysmal.lock) from here to the
// end of the process, so that a second run into the same folder, even one started at the same
// moment, is refused at once with the holder's pid; the lock dies with its process.
void prepare_output_dir(const std::string& dir, bool overwrite);
// The lock alone (a resumed run's folder). Throws ConfigError naming the holder's pid.
void lock_output_dir(const std::string& dir);

// 64-bit FNV-1a of text, as 16 hex digits: the pipeline hash written into every output header.
std::string fnv1a_hex(const std::string& text);

// How the process's CSV series are written (the pipeline's output.compress and
// output.precision; docs/pipeline.md): compressed, a time series (a file whose first column is
// "step"; the per-hold tables stay plain) goes to "<file>.gz" (gzip, read by
// pandas, zcat and the project's scripts as it is); precision is the significant digits of each
// value of a time series, except the step and time columns, which keep 12 (a step is an integer,
// exact either way); the per-hold tables keep 12 digits.
struct CsvFormat {
  bool compress = false;
  int precision = 12;
};

// A CSV file: first line "# dysmal <what> pipeline_hash=<hash>", then the column header.
class CsvWriter {
 public:
  // When set (a resumed run), open() appends to an existing file instead of replacing it.
  static void set_append_existing(bool append);
  // Process-wide, like the append flag: set by the pipeline loader before any file is opened.
  static void set_format(const CsvFormat& format);
  static const CsvFormat& format();
  CsvWriter();
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;  // registered by address (flush_all)
  CsvWriter& operator=(const CsvWriter&) = delete;
  // Flushes every open CSV of the process: the shear driver calls it before each checkpoint, so
  // that the files hold at least every row up to the checkpoint (resume trims the rest).
  static void flush_all();
  void open(const std::string& path, const std::string& what, const std::string& hash,
            const std::vector<std::string>& columns);
  bool is_open() const { return out_.is_open() || gz_ != nullptr; }
  void row(const std::vector<double>& values);
  // A compressed file is flushed to a point a reader can decode (a gzip sync flush). Then the
  // file must still be the one at its path: one removed or replaced while the run writes it (a
  // git stash, checkout or reset of a running run's folder does that) would take every row from
  // then on with it, so flush() throws, naming it; flush_all() runs before each checkpoint, so
  // no checkpoint is written past the rows on disk.
  void flush();
  void close();

 private:
  void write(const std::string& text);
  void remember_file();  // the open file's identity (device, inode), for flush()'s check
  std::ofstream out_;
  std::string file_;
  std::uint64_t dev_ = 0, ino_ = 0;
  bool identity_known_ = false;
  void* gz_ = nullptr;  // a zlib gzFile while writing a compressed series
  std::string gz_path_;
  std::size_t columns_ = 0;
  std::vector<int> digits_;  // per column
};

// Whole state (nodes, bubbles, walls, box, time) as JSON with round-trip precision.
// with_dynamics adds forces and masses, so that a resumed run continues bit for bit.
json state_to_json(const State& s, bool with_dynamics = false);
// Rebuilds nodes, bubbles, walls and time from state_to_json's output into s (box and materials
// are taken from the pipeline). Wall velocities are restored only with wall_motion (a resumed
// run); a new run from a saved state keeps the pipeline's. Throws ConfigError naming path.
void state_from_json(const json& j, State& s, const std::string& path, bool wall_motion = true);
// Writes text to path through a temporary file and a rename, so a reader never sees half a file.
// before_rename, when given, runs between the two (a test hook's pause, engine/Checkpoint.cc).
void write_file_atomic(const std::string& path, const std::string& text,
                       const std::function<void()>& before_rename = {});
void write_state_file(const State& s, const std::string& path);
// Keeps the header lines of a CSV file and the rows for which keep(first column) is true. A
// series written compressed (path + ".gz" exists) is filtered there and written compressed
// again: what a kill left after its last sync flush (a cut line, a cut gzip block) is dropped.
void filter_csv_rows(const std::string& path, const std::function<bool(double)>& keep);
// A resumed run's check of one time series (first column "step") after filter_csv_rows: its
// rows must reach the checkpoint's step within twice the file's own spacing of rows (the
// largest step difference among its last steps, each step counted once however many rows it
// has). Throws, naming the file and both steps, where they stop short: the rows between are gone
// (the file was replaced or cut after the checkpoint was written), and resuming would leave a
// silent gap. A file of fewer than 3 steps is not judged.
void check_series_reaches(const std::string& path, long long step);
// The text of a CSV file or of its compressed copy (path + ".gz", or path itself when it ends in
// ".gz"), decoded as far as it is readable; empty if neither exists.
std::string read_csv_text(const std::string& path);

}  // namespace dysmal
