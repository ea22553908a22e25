// Validated reading of one JSON object of the pipeline: typed getters with defaults and ranges,
// unknown-key detection with a suggestion, and the resolved values (defaults filled in) for --check.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dysmal {

using json = nlohmann::json;

// A bad pipeline: names the JSON path and says what is wrong with the value there.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& path, const std::string& what);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// An allowed interval for a number.
struct Bound {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;
  static Bound positive() { return {0.0, std::nullopt, true, false}; }
  static Bound non_negative() { return {0.0, std::nullopt, false, false}; }
  static Bound at_least(double v) { return {v, std::nullopt, false, false}; }
  static Bound closed(double a, double b) { return {a, b, false, false}; }
  static Bound above_below(double a, double b) { return {a, b, true, true}; }
  bool contains(double v) const;
  std::string describe() const;
};

class Params {
 public:
  // j must be an object; resolved receives the values read, defaults included.
  Params(const json& j, std::string path, json* resolved);

  const std::string& path() const { return path_; }
  std::string path_of(const std::string& key) const;
  bool has(const std::string& key) const { return j_->contains(key); }

  // Each getter: nullopt default means required. The value is recorded as used.
  double real(const std::string& key, std::optional<double> def, Bound bound = {});
  long long integer(const std::string& key, std::optional<long long> def, Bound bound = {});
  bool flag(const std::string& key, std::optional<bool> def);
  std::string text(const std::string& key, std::optional<std::string> def);
  // Fails for a missing required key, naming instead an unknown key that looks like it.
  [[noreturn]] void fail_missing(const std::string& key, const std::string& what) const;
  // An output file name: a plain name inside the run's output directory (no path separators,
  // not "." or "..", not empty, at most 100 characters).
  std::string file_name(const std::string& key, const std::string& def);
  std::string choice(const std::string& key, std::optional<std::string> def,
                     const std::vector<std::string>& allowed);
  // A fixed-length (length > 0) or any-length (length == 0) list of numbers.
  std::vector<double> reals(const std::string& key, std::optional<std::vector<double>> def,
                            std::size_t length = 0, Bound bound = {});
  // Nested object; an absent optional object reads as {}.
  Params object(const std::string& key, bool required = false);
  // A list of objects.
  std::vector<Params> objects(const std::string& key, bool required = false);
  // A raw value, checked only for presence; recorded as given.
  const json& raw(const std::string& key);

  // Fails on any key that no getter asked for, suggesting the nearest known key.
  void finish() const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const json& need(const std::string& key);
  const json* j_;
  std::string path_;
  json* resolved_;
  std::vector<std::string> used_;
};

// Edit distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
// The candidate nearest to word, or "" when none is near enough to be a plausible typo.
std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates);
std::string json_type_name(const json& j);

}  // namespace dysmal
