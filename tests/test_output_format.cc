// The series' format (output.compress, output.precision; docs/pipeline.md): a compressed series
// reads back as the text a plain one holds, a resume's trim works on it and drops what a kill cut
// short, and the precision leaves the step and time columns at 12 digits.
#include <doctest/doctest.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/Output.h"

namespace fs = std::filesystem;
using namespace dysmal;

namespace {
std::string tmp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("dysmal_output_format_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}
std::string write_series(const std::string& dir, const CsvFormat& format) {
  CsvWriter::set_format(format);
  {
    CsvWriter w;
    w.open(dir + "/s.csv", "s", "abc", {"step", "time", "value"});
    for (int k = 0; k < 5; ++k) w.row({double(k * 250), k * 2.5e-4, 1.0 / 3.0 + k});
    w.close();
  }
  CsvWriter::set_format(CsvFormat{});
  return read_csv_text(dir + "/s.csv");
}
}  // namespace

TEST_CASE(
    "a compressed series reads back as the plain one and the precision spares step and time") {
  const std::string plain_dir = tmp_dir("plain"), gz_dir = tmp_dir("gz");
  const std::string plain = write_series(plain_dir, CsvFormat{false, 12});
  const std::string gz = write_series(gz_dir, CsvFormat{true, 12});
  CHECK(fs::exists(gz_dir + "/s.csv.gz"));
  CHECK_FALSE(fs::exists(gz_dir + "/s.csv"));
  CHECK(gz == plain);
  CHECK(plain.find("\n1000,0.001,4.33333333333\n") != std::string::npos);  // %.12g, as before
  const std::string short_dir = tmp_dir("short");
  const std::string p6 = write_series(short_dir, CsvFormat{false, 6});
  CHECK(p6.find("\n1000,0.001,4.33333\n") !=
        std::string::npos);  // values at 6 digits, step and time exact
  // a table whose first column is not the step stays plain, at 12 digits, whatever the format
  CsvWriter::set_format(CsvFormat{true, 6});
  {
    CsvWriter w;
    w.open(gz_dir + "/table.csv", "t", "abc", {"wall_shear_rate", "y"});
    w.row({36.682420857953204, 0.5});
  }
  CsvWriter::set_format(CsvFormat{});
  CHECK(read_csv_text(gz_dir + "/table.csv").find("\n36.682420858,0.5\n") != std::string::npos);
  CHECK(fs::exists(gz_dir + "/table.csv"));
}

TEST_CASE("a resume's trim works on a compressed series and drops a block a kill cut short") {
  const std::string dir = tmp_dir("trim");
  write_series(dir, CsvFormat{true, 12});
  // A kill in the middle of a write: a second gzip member cut after a few bytes.
  {
    std::string cut;
    gzFile g = gzopen((dir + "/extra.gz").c_str(), "wb");
    gzputs(g, "1250,0.0003125,9\n1500,0.000375,10\n");
    gzclose(g);
    std::ifstream in(dir + "/extra.gz", std::ios::binary);
    cut.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    std::ofstream out(dir + "/s.csv.gz", std::ios::binary | std::ios::app);
    out << cut.substr(0, cut.size() / 2);
  }
  filter_csv_rows(dir + "/s.csv", [](double step) { return step <= 500; });
  const std::string text = read_csv_text(dir + "/s.csv");
  CHECK(text ==
        "# dysmal s pipeline_hash=abc\nstep,time,value\n0,0,0.333333333333\n"
        "250,0.00025,1.33333333333\n500,0.0005,2.33333333333\n");
  CHECK_FALSE(fs::exists(dir + "/s.csv"));  // still compressed
}

TEST_CASE("a plain series' trim drops a last line a kill cut short") {
  const std::string dir = tmp_dir("trim_plain");
  write_series(dir, CsvFormat{false, 12});
  { std::ofstream(dir + "/s.csv", std::ios::app) << "12"; }  // the start of "1250,..."
  filter_csv_rows(dir + "/s.csv", [](double step) { return step <= 500; });
  const std::string text = read_csv_text(dir + "/s.csv");
  CHECK(text.size() > 0);
  CHECK(text.substr(text.size() - 26) == "\n500,0.0005,2.33333333333\n");
}

TEST_CASE("a series replaced or removed under its writer stops the next flush, naming it") {
  for (const bool compress : {false, true}) {
    const std::string dir = tmp_dir(compress ? "replaced_gz" : "replaced");
    const std::string file = dir + (compress ? "/s.csv.gz" : "/s.csv");
    CsvWriter::set_format(CsvFormat{compress, 12});
    CsvWriter w;
    w.open(dir + "/s.csv", "s", "abc", {"step", "value"});
    w.row({0, 1});
    CHECK_NOTHROW(w.flush());
    // What git does to a tracked file: the old one unlinked, a new one at the path.
    const std::string copy = dir + "/copy";
    fs::copy_file(file, copy);
    fs::remove(file);
    fs::rename(copy, file);
    w.row({250, 2});
    try {
      w.flush();
      FAIL("flush() did not notice the replaced file");
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      CHECK(what.find(file + " was replaced") != std::string::npos);
    }
    fs::remove(file);
    try {
      w.flush();
      FAIL("flush() did not notice the removed file");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()).find(file + " was removed") != std::string::npos);
    }
    CsvWriter::set_format(CsvFormat{});
  }
}

TEST_CASE("a resume refuses a series whose rows stop short of the checkpoint") {
  const std::string dir = tmp_dir("reaches");
  write_series(dir, CsvFormat{true, 12});  // rows at steps 0, 250, ..., 1000
  CHECK_NOTHROW(check_series_reaches(dir + "/s.csv", 1000));
  CHECK_NOTHROW(check_series_reaches(dir + "/s.csv", 1499));  // within two rows' spacing
  CHECK_NOTHROW(check_series_reaches(dir + "/s.csv", 1500));
  try {
    check_series_reaches(dir + "/s.csv", 1501);
    FAIL("a gap of more than two rows passed");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK(what.find("s.csv.gz: its rows end at step 1000, 501 steps before the checkpoint's step "
                    "1501 (the file has a row every 250 steps)") != std::string::npos);
  }
  // A table (first column not the step) and a series of fewer than 3 rows are not judged.
  {
    std::ofstream(dir + "/table.csv") << "# dysmal t pipeline_hash=abc\nwall_shear_rate,y\n1,2\n";
    std::ofstream(dir + "/two.csv") << "# dysmal t pipeline_hash=abc\nstep,y\n0,1\n10,2\n";
  }
  CHECK_NOTHROW(check_series_reaches(dir + "/table.csv", 1000000));
  CHECK_NOTHROW(check_series_reaches(dir + "/two.csv", 1000000));
}
