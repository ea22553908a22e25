// Reading JSON files (pipelines, states, checkpoints' neighbours): size caps, syntax errors
// with line and column, and refused duplicate keys.
// Duplicate keys in a JSON text: nlohmann keeps the last one silently, which can hide an invalid
// value, so every pipeline and state file is scanned for them before it is used.
#pragma once

#include <cstdint>
#include <string>

#include "engine/Params.h"

namespace dysmal {

// Throws ConfigError naming the key's JSON path and both values when an object of the
// (already syntax-checked) text repeats a key; `file` names the text in the message.
void refuse_duplicate_keys(const std::string& text, const std::string& file);

// A JSON library message without the library's own prefixes ("[json.exception.parse_error.101]
// parse error at line 1, column 13: "), for messages that give the place themselves.
std::string plain_json_message(const std::string& what);

// What a JSON file is, for the checks and messages of read_json_file.
struct JsonFileKind {
  std::string what = "pipeline file";  // in messages: "pipeline file \"x.json\" ..."
  std::string where;                   // the JSON path that named the file ("" = top)
  std::uintmax_t max_bytes = std::uintmax_t(64) << 20;
};
// Reads a regular file under the size cap as JSON, refusing duplicate keys; a name ending in .gz
// is read as gzip-compressed text (the cap applies to the decoded text). Every problem is a
// ConfigError at kind.where naming the file.
json read_json_file(const std::string& path, const JsonFileKind& kind = {});

}  // namespace dysmal
