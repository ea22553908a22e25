// Duplicate keys in a JSON text: nlohmann keeps the last one silently, which can hide an invalid
// value, so every pipeline and state file is scanned for them before it is used.
#pragma once

#include <string>

namespace dysmal {

// Throws ConfigError naming the key's JSON path and both values when an object of the
// (already syntax-checked) text repeats a key; `file` names the text in the message.
void refuse_duplicate_keys(const std::string& text, const std::string& file);

// A JSON library message without the library's own prefixes ("[json.exception.parse_error.101]
// parse error at line 1, column 13: "), for messages that give the place themselves.
std::string plain_json_message(const std::string& what);

}  // namespace dysmal
