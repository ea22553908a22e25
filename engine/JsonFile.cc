// JSON files: read_json_file, and the duplicate-key scan (a SAX pass over the text that keeps,
// per open object, the keys seen and a short form of their values).
#include "engine/JsonFile.h"

#include <fmt/format.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "engine/Params.h"

namespace dysmal {

namespace {
class DuplicateScan : public nlohmann::json_sax<json> {
 public:
  explicit DuplicateScan(std::string file) : file_(std::move(file)) {}
  bool null() override { return value("null"); }
  bool boolean(bool v) override { return value(v ? "true" : "false"); }
  bool number_integer(number_integer_t v) override { return value(std::to_string(v)); }
  bool number_unsigned(number_unsigned_t v) override { return value(std::to_string(v)); }
  bool number_float(number_float_t, const string_t& s) override { return value(s); }
  bool string(string_t& s) override { return value(json(s).dump()); }
  bool binary(binary_t&) override { return value("<binary>"); }
  bool start_object(std::size_t) override {
    value("{...}", true);
    frames_.push_back(Frame{true, {}, "", 0});
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override {
    value("[...]", true);
    frames_.push_back(Frame{false, {}, "", 0});
    return true;
  }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    auto it = f.values.find(k);
    if (it != f.values.end()) duplicate_first_ = it->second, duplicate_ = true;
    f.key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  struct Frame {
    bool object;
    std::map<std::string, std::string> values;
    std::string key;
    std::size_t index;
  };
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.object)
        p += (p.empty() ? "" : ".") + f.key;
      else
        p += fmt::format("[{}]", f.index);
    }
    return p;
  }
  // A value (or the start of a container) in the innermost frame.
  // A container's index in its array advances when it closes.
  bool value(const std::string& text, bool container = false) {
    if (frames_.empty()) return true;
    Frame& f = frames_.back();
    if (!f.object) {
      if (!container) ++f.index;
      return true;
    }
    if (duplicate_)
      throw ConfigError(
          path(), fmt::format("{} gives the key \"{}\" twice in one object: first {}, then {}; "
                              "keep one",
                              file_, f.key, duplicate_first_, text));
    f.values[f.key] = text;
    return true;
  }
  bool close() {
    frames_.pop_back();
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  std::string file_;
  std::vector<Frame> frames_;
  bool duplicate_ = false;
  std::string duplicate_first_;
};
}  // namespace

void refuse_duplicate_keys(const std::string& text, const std::string& file) {
  DuplicateScan scan(file);
  json::sax_parse(text, &scan);
}

std::string plain_json_message(const std::string& what) {
  std::string m = what;
  if (m.rfind("[json.exception.", 0) == 0) {
    const auto close = m.find("] ");
    if (close != std::string::npos) m = m.substr(close + 2);
  }
  if (m.rfind("parse error", 0) == 0) {
    const auto colon = m.find(": ");
    if (colon != std::string::npos) m = m.substr(colon + 2);
  }
  return m;
}

namespace fs = std::filesystem;

namespace {
bool gzipped(const std::string& path) {
  return path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
}

std::string read_plain_text(const std::string& path, const JsonFileKind& kind) {
  std::ifstream in(path);
  if (!in) throw ConfigError(kind.where, fmt::format("cannot open {} \"{}\"", kind.what, path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A gzip-compressed JSON file (a finished study keeps its states so: docs/study.md), decoded
// whole; the size cap applies to the decoded text, and a damaged or cut stream is an error.
std::string read_gzip_text(const std::string& path, const JsonFileKind& kind) {
  gzFile g = gzopen(path.c_str(), "rb");
  if (!g) throw ConfigError(kind.where, fmt::format("cannot open {} \"{}\"", kind.what, path));
  std::string text;
  std::vector<char> buf(1 << 16);
  int n = 0;
  while ((n = gzread(g, buf.data(), unsigned(buf.size()))) > 0) {
    text.append(buf.data(), std::size_t(n));
    if (text.size() > kind.max_bytes) {
      gzclose(g);
      throw ConfigError(kind.where,
                        fmt::format("{} \"{}\" decodes to more than the limit of {} MiB", kind.what,
                                    path, kind.max_bytes >> 20));
    }
  }
  int err = Z_OK;
  const char* msg = n < 0 ? gzerror(g, &err) : nullptr;
  const std::string why = msg ? msg : "";
  gzclose(g);
  if (n < 0)
    throw ConfigError(
        kind.where, fmt::format("{} \"{}\" is not a readable gzip file: {}", kind.what, path, why));
  return text;
}
}  // namespace

json read_json_file(const std::string& path, const JsonFileKind& kind) {
  // A regular file under a size cap (not a device or a pipe that never ends).
  std::error_code ec;
  const std::string& what = kind.what;
  if (!fs::is_regular_file(path, ec))
    throw ConfigError(
        kind.where, fmt::format("{} \"{}\" {}", what, path,
                                fs::exists(path, ec) ? "is not a regular file" : "does not exist"));
  if (fs::file_size(path, ec) > kind.max_bytes)
    throw ConfigError(kind.where, fmt::format("{} \"{}\" is larger than the limit of {} MiB", what,
                                              path, kind.max_bytes >> 20));
  const std::string s = gzipped(path) ? read_gzip_text(path, kind) : read_plain_text(path, kind);
  try {
    json parsed = json::parse(s);
    refuse_duplicate_keys(s, path);
    return parsed;
  } catch (const json::parse_error& e) {
    // Turn the byte offset into a line and column for the user.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < s.size(); ++i) {
      if (s[i] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
    throw ConfigError(kind.where, fmt::format("{} is not valid JSON (line {}, column {}): {}", path,
                                              line, col, plain_json_message(e.what())));
  }
}

}  // namespace dysmal
