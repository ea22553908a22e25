// Validated reading of pipeline JSON: see Params.h.
#include "engine/Params.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace dysmal {

ConfigError::ConfigError(const std::string& path, const std::string& what)
    : std::runtime_error(fmt::format("config error at {}: {}", path.empty() ? "(top)" : path, what)),
      path_(path) {}

bool Bound::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo && (lo_open ? v <= *lo : v < *lo)) return false;
  if (hi && (hi_open ? v >= *hi : v > *hi)) return false;
  return true;
}

std::string Bound::describe() const {
  if (lo && hi) return fmt::format("in {}{:g}, {:g}{}", lo_open ? "(" : "[", *lo, *hi, hi_open ? ")" : "]");
  if (lo) return fmt::format("{} {:g}", lo_open ? ">" : ">=", *lo);
  if (hi) return fmt::format("{} {:g}", hi_open ? "<" : "<=", *hi);
  return "finite";
}

std::string json_type_name(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "boolean";
  if (j.is_number()) return "number";
  if (j.is_string()) return "string";
  if (j.is_array()) return "array";
  return "object";
}

Params::Params(const json& j, std::string path, json* resolved)
    : j_(&j), path_(std::move(path)), resolved_(resolved) {
  if (!j.is_object())
    throw ConfigError(path_, fmt::format("expected an object, got {} {}", json_type_name(j), j.dump()));
  if (resolved_ && !resolved_->is_object()) *resolved_ = json::object();
}

std::string Params::path_of(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void Params::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(key.empty() ? path_ : path_of(key), what);
}

const json& Params::need(const std::string& key) {
  used_.push_back(key);
  if (!j_->contains(key)) fail_missing(key, "required value is missing");
  return j_->at(key);
}

double Params::real(const std::string& key, std::optional<double> def, Bound bound) {
  used_.push_back(key);
  double v;
  if (!j_->contains(key)) {
    if (!def) fail_missing(key, fmt::format("required number is missing (must be {})", bound.describe()));
    v = *def;
  } else {
    const json& x = j_->at(key);
    if (!x.is_number()) fail(key, fmt::format("expected a number, got {} {}", json_type_name(x), x.dump()));
    v = x.get<double>();
    if (!bound.contains(v)) fail(key, fmt::format("must be {}, got {}", bound.describe(), x.dump()));
  }
  if (resolved_) (*resolved_)[key] = v;
  return v;
}

long long Params::integer(const std::string& key, std::optional<long long> def, Bound bound) {
  used_.push_back(key);
  long long v;
  if (!j_->contains(key)) {
    if (!def) fail_missing(key, fmt::format("required integer is missing (must be {})", bound.describe()));
    v = *def;
  } else {
    const json& x = j_->at(key);
    const bool integral = x.is_number_integer() ||
                          (x.is_number_float() && std::floor(x.get<double>()) == x.get<double>() &&
                           std::abs(x.get<double>()) < 9e15);
    if (!integral) fail(key, fmt::format("expected an integer, got {} {}", json_type_name(x), x.dump()));
    v = x.is_number_integer() ? x.get<long long>() : static_cast<long long>(x.get<double>());
    if (!bound.contains(static_cast<double>(v)))
      fail(key, fmt::format("must be {}, got {}", bound.describe(), x.dump()));
  }
  if (resolved_) (*resolved_)[key] = v;
  return v;
}

bool Params::flag(const std::string& key, std::optional<bool> def) {
  used_.push_back(key);
  bool v;
  if (!j_->contains(key)) {
    if (!def) fail_missing(key, "required boolean is missing");
    v = *def;
  } else {
    const json& x = j_->at(key);
    if (!x.is_boolean()) fail(key, fmt::format("expected true or false, got {} {}", json_type_name(x), x.dump()));
    v = x.get<bool>();
  }
  if (resolved_) (*resolved_)[key] = v;
  return v;
}

std::string Params::file_name(const std::string& key, const std::string& def) {
  const std::string v = text(key, def);
  if (v.empty() || v == "." || v == ".." || v.size() > 100 || v.find('/') != std::string::npos ||
      v.find('\\') != std::string::npos || v.find('\0') != std::string::npos)
    fail(key, fmt::format("\"{}\" is not a plain file name: outputs are written inside the run's output directory, "
                          "under names without a path (at most 100 characters)", v));
  return v;
}

std::string Params::text(const std::string& key, std::optional<std::string> def) {
  used_.push_back(key);
  std::string v;
  if (!j_->contains(key)) {
    if (!def) fail_missing(key, "required string is missing");
    v = *def;
  } else {
    const json& x = j_->at(key);
    if (!x.is_string()) fail(key, fmt::format("expected a string, got {} {}", json_type_name(x), x.dump()));
    v = x.get<std::string>();
  }
  if (resolved_) (*resolved_)[key] = v;
  return v;
}

std::string Params::choice(const std::string& key, std::optional<std::string> def,
                           const std::vector<std::string>& allowed) {
  const std::string v = text(key, def);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
    const std::string near = nearest_word(v, allowed);
    fail(key, fmt::format("\"{}\" is not one of {}{}", v, list,
                          near.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", near)));
  }
  return v;
}

std::vector<double> Params::reals(const std::string& key, std::optional<std::vector<double>> def,
                                  std::size_t length, Bound bound) {
  used_.push_back(key);
  std::vector<double> v;
  if (!j_->contains(key)) {
    if (!def) fail_missing(key, "required list of numbers is missing");
    v = *def;
  } else {
    const json& x = j_->at(key);
    if (!x.is_array()) fail(key, fmt::format("expected a list of numbers, got {} {}", json_type_name(x), x.dump()));
    if (length && x.size() != length)
      fail(key, fmt::format("expected a list of {} numbers, got {} {}", length, x.size(), x.dump()));
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::string item = fmt::format("{}[{}]", key, i);
      if (!x[i].is_number()) fail(item, fmt::format("expected a number, got {} {}", json_type_name(x[i]), x[i].dump()));
      const double d = x[i].get<double>();
      if (!bound.contains(d)) fail(item, fmt::format("must be {}, got {}", bound.describe(), x[i].dump()));
      v.push_back(d);
    }
  }
  if (resolved_) (*resolved_)[key] = v;
  return v;
}

Params Params::object(const std::string& key, bool required) {
  static const json empty = json::object();
  used_.push_back(key);
  if (!j_->contains(key)) {
    if (required) fail_missing(key, "required object is missing");
    return Params(empty, path_of(key), resolved_ ? &(*resolved_)[key] : nullptr);
  }
  return Params(j_->at(key), path_of(key), resolved_ ? &(*resolved_)[key] : nullptr);
}

std::vector<Params> Params::objects(const std::string& key, bool required) {
  used_.push_back(key);
  std::vector<Params> out;
  if (!j_->contains(key)) {
    if (required) fail_missing(key, "required list is missing");
    if (resolved_) (*resolved_)[key] = json::array();
    return out;
  }
  const json& x = j_->at(key);
  if (!x.is_array()) fail(key, fmt::format("expected a list of objects, got {} {}", json_type_name(x), x.dump()));
  json* arr = nullptr;
  if (resolved_) {
    (*resolved_)[key] = json::array();
    arr = &(*resolved_)[key];
    for (std::size_t i = 0; i < x.size(); ++i) arr->push_back(json::object());
  }
  for (std::size_t i = 0; i < x.size(); ++i)
    out.emplace_back(x[i], fmt::format("{}[{}]", path_of(key), i), arr ? &(*arr)[i] : nullptr);
  return out;
}

const json& Params::raw(const std::string& key) {
  const json& x = need(key);
  if (resolved_) (*resolved_)[key] = x;
  return x;
}

void Params::fail_missing(const std::string& key, const std::string& what) const {
  // A misspelling of the missing key is the likelier mistake: name it rather than the absence.
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    if (std::find(used_.begin(), used_.end(), it.key()) != used_.end()) continue;
    if (nearest_word(it.key(), {key}) == key)
      fail(it.key(), fmt::format("unknown key (did you mean \"{}\"? {} is required here)", key, key));
  }
  fail(key, what);
}

void Params::finish() const {
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    if (std::find(used_.begin(), used_.end(), it.key()) != used_.end()) continue;
    const std::string near = nearest_word(it.key(), used_);
    std::string known;
    std::vector<std::string> sorted = used_;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    for (const auto& k : sorted) known += (known.empty() ? "" : ", ") + k;
    fail(it.key(), fmt::format("unknown key{}; known keys here: {}",
                               near.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", near), known));
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

}  // namespace dysmal
