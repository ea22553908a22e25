// CSV series: the writer (plain or gzip-compressed, at the pipeline's precision; process-wide
// format and append flag), and reading back and trimming a series for a resume (engine/Output.h).
#include <fmt/format.h>
#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "engine/Output.h"

namespace dysmal {

namespace fs = std::filesystem;

namespace {
bool csv_append_existing = false;
CsvFormat csv_format;
}  // namespace
void CsvWriter::set_append_existing(bool append) {
  csv_append_existing = append;
}
void CsvWriter::set_format(const CsvFormat& format) {
  csv_format = format;
}
const CsvFormat& CsvWriter::format() {
  return csv_format;
}

namespace {
std::vector<CsvWriter*>& open_writers() {
  static std::vector<CsvWriter*> writers;
  return writers;
}
}  // namespace

CsvWriter::CsvWriter() {
  open_writers().push_back(this);
}

CsvWriter::~CsvWriter() {
  auto& w = open_writers();
  w.erase(std::remove(w.begin(), w.end(), this), w.end());
  if (gz_) gzclose(static_cast<gzFile>(gz_));  // (no throwing from here; close() reports)
}

void CsvWriter::close() {
  identity_known_ = false;
  if (gz_) {
    const int rc = gzclose(static_cast<gzFile>(gz_));
    gz_ = nullptr;
    if (rc != Z_OK)
      throw std::runtime_error(
          fmt::format("cannot finish writing {} (zlib error {})", gz_path_, rc));
  }
  if (out_.is_open()) out_.close();
}

void CsvWriter::remember_file() {
  struct stat st {};
  identity_known_ = ::stat(file_.c_str(), &st) == 0;
  if (identity_known_) dev_ = std::uint64_t(st.st_dev), ino_ = std::uint64_t(st.st_ino);
}

void CsvWriter::flush() {
  if (gz_) {
    if (gzflush(static_cast<gzFile>(gz_), Z_SYNC_FLUSH) != Z_OK)
      throw std::runtime_error(fmt::format("cannot write {}: {}", gz_path_, std::strerror(errno)));
  } else {
    out_.flush();
  }
  if (!identity_known_) return;
  struct stat st {};
  const bool there = ::stat(file_.c_str(), &st) == 0;
  if (there && std::uint64_t(st.st_dev) == dev_ && std::uint64_t(st.st_ino) == ino_) return;
  throw std::runtime_error(fmt::format(
      "{} was {} while this run was writing it (a git stash, checkout or reset of a running "
      "run's folder does this): the rows written since went to the removed file. Stopping "
      "without a new checkpoint; restore the folder's files and resume from its last checkpoint",
      file_, there ? "replaced" : "removed"));
}

void CsvWriter::flush_all() {
  for (CsvWriter* w : open_writers())
    if (w->is_open()) w->flush();
}

void CsvWriter::write(const std::string& text) {
  if (gz_) {
    if (gzwrite(static_cast<gzFile>(gz_), text.data(), unsigned(text.size())) != int(text.size()))
      throw std::runtime_error(fmt::format("cannot write {}: {}", gz_path_, std::strerror(errno)));
  } else {
    out_ << text;
  }
}

void CsvWriter::open(const std::string& path, const std::string& what, const std::string& hash,
                     const std::vector<std::string>& columns) {
  columns_ = columns.size();
  // Only a time series (first column "step") is compressed and written at output.precision; the
  // per-hold tables stay plain text at 12 digits (their rate labels are matched against
  // summary.csv).
  const bool series = !columns.empty() && columns[0] == "step";
  const bool compress = csv_format.compress && series;
  digits_.assign(columns.size(), series ? csv_format.precision : 12);
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == "step" || columns[i] == "time") digits_[i] = 12;
  const std::string file = compress ? path + ".gz" : path;
  file_ = file;
  identity_known_ = false;
  // An existing file that is empty (a run killed before its first flush) gets its header.
  const bool append = csv_append_existing && fs::exists(file) && fs::file_size(file) > 0;
  if (compress) {
    // Appending starts a new gzip member; readers (zlib, Python's gzip, pandas) read them as one.
    gzFile g = gzopen(file.c_str(), append ? "ab6" : "wb6");
    if (!g)
      throw std::runtime_error(fmt::format("cannot {} {}", append ? "append to" : "write", file));
    gz_ = g;
    gz_path_ = file;
    remember_file();
    if (append) return;
  } else if (append) {
    out_.open(file, std::ios::app);
    if (!out_) throw std::runtime_error(fmt::format("cannot append to {}", file));
    remember_file();
    return;
  } else {
    out_.open(file);
    if (!out_) throw std::runtime_error(fmt::format("cannot write {}", file));
    remember_file();
  }
  std::string head = "# dysmal " + what + " pipeline_hash=" + hash + "\n";
  for (std::size_t i = 0; i < columns.size(); ++i) head += (i ? "," : "") + columns[i];
  head += "\n";
  write(head);
  flush();  // the header is on disk before the first row, whatever happens later
}

void CsvWriter::row(const std::vector<double>& values) {
  std::string line;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) line += ',';
    const int digits = i < digits_.size() ? digits_[i] : csv_format.precision;
    line += fmt::format("{:.{}g}", values[i], digits);
  }
  line += '\n';
  write(line);
}

namespace {
bool ends_with_gz(const std::string& path) {
  return path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
}
// The file a series is in: path itself, or its compressed copy path + ".gz" when only that
// exists; empty when neither does.
std::string existing_series_file(const std::string& path) {
  if (!ends_with_gz(path) && !fs::exists(path) && fs::exists(path + ".gz")) return path + ".gz";
  return fs::exists(path) ? path : std::string();
}
std::string read_gz(const std::string& file) {
  gzFile g = gzopen(file.c_str(), "rb");
  if (!g) return {};
  std::string text;
  std::vector<char> buf(1 << 16);
  for (;;) {  // a stream cut by a kill reads up to its last complete block, then stops
    const int n = gzread(g, buf.data(), unsigned(buf.size()));
    if (n <= 0) break;
    text.append(buf.data(), std::size_t(n));
  }
  gzclose(g);
  return text;
}
void write_gz_atomic(const std::string& file, const std::string& text) {
  const std::string tmp = file + ".tmp";
  gzFile g = gzopen(tmp.c_str(), "wb6");
  if (!g) throw std::runtime_error(fmt::format("cannot write {}", tmp));
  const bool ok =
      text.empty() || gzwrite(g, text.data(), unsigned(text.size())) == int(text.size());
  if (gzclose(g) != Z_OK || !ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot write {}: {}", tmp, std::strerror(errno)));
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot rename {} to {}: {}", tmp, file, ec.message()));
}
}  // namespace

std::string read_csv_text(const std::string& path) {
  if (ends_with_gz(path)) return read_gz(path);
  if (fs::exists(path)) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (fs::exists(path + ".gz")) return read_gz(path + ".gz");
  return {};
}

void filter_csv_rows(const std::string& path, const std::function<bool(double)>& keep) {
  const std::string file = existing_series_file(path);
  if (file.empty()) return;
  const std::string text = read_csv_text(file);
  std::string kept;
  bool have_columns = false;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) break;  // a line a kill cut short: never a row to keep
    const std::string line = text.substr(at, nl - at);
    at = nl + 1;
    if (line.empty()) continue;
    if (line[0] == '#' || !have_columns) {  // provenance comment, then the column header
      have_columns |= line[0] != '#';
      kept += line + "\n";
      continue;
    }
    char* end = nullptr;
    const double first = std::strtod(line.c_str(), &end);
    if (end != line.c_str() && keep(first)) kept += line + "\n";
  }
  if (ends_with_gz(file))
    write_gz_atomic(file, kept);
  else
    write_file_atomic(file, kept);
}

void check_series_reaches(const std::string& path, long long step) {
  const std::string file = existing_series_file(path);
  if (file.empty()) return;
  const std::string text = read_csv_text(file);
  std::vector<double> steps;  // the first column of every row, in file order
  bool have_columns = false, series = false;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) break;
    const std::string line = text.substr(at, nl - at);
    at = nl + 1;
    if (line.empty() || line[0] == '#') continue;
    if (!have_columns) {
      have_columns = true;
      series = line.rfind("step,", 0) == 0 || line == "step";
      if (!series) return;  // a per-hold table, not a time series
      continue;
    }
    char* end = nullptr;
    const double first = std::strtod(line.c_str(), &end);
    // (a file of several rows per step, one per bubble or contact, counts each step once)
    if (end != line.c_str() && (steps.empty() || first != steps.back())) steps.push_back(first);
  }
  if (steps.size() < 3) return;
  // The file's own spacing: the largest step between its last steps (up to ten).
  double spacing = 0;
  for (std::size_t i = steps.size() > 10 ? steps.size() - 10 : 1; i < steps.size(); ++i)
    spacing = std::max(spacing, steps[i] - steps[i - 1]);
  const double last = steps.back();
  if (double(step) - last <= 2 * spacing) return;
  throw std::runtime_error(fmt::format(
      "{}: its rows end at step {:.0f}, {:.0f} steps before the checkpoint's step {} (the file "
      "has a row every {:.0f} steps): the rows between are gone, so the file was replaced or cut "
      "after the checkpoint was written (a git stash, checkout or reset of a running run's "
      "folder does this). Resuming would leave a gap. Restore the file as the run left it, or "
      "resume from a checkpoint its rows reach",
      file, last, double(step) - last, step, spacing));
}

}  // namespace dysmal
