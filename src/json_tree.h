// json_tree.h (private) -- a JSON document as a tree that keeps what the scene reader needs and
// nlohmann::json's DOM loses: the exact text of every number and the line of every value.
// Parsing itself is nlohmann::json's (SAX interface); this file only records.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace penumbra::detail {

struct Json_node {
  enum class Kind { null_value, boolean, number, string, array, object };
  Kind kind = Kind::null_value;
  bool boolean = false;
  std::string text;  // number: its text as written; string: its value
  std::vector<Json_node> items;                            // array
  std::vector<std::pair<std::string, Json_node>> members;  // object, in file order
  int line = 0;                                            // line (1-based) where the value starts
  const Json_node* get(const std::string& key) const;      // member or nullptr
};

const char* kind_name(Json_node::Kind k);

// Parses `text`; throws std::runtime_error("LINE: message") on a syntax error or a duplicate key.
Json_node parse_json(const std::string& text);

// `s` as a JSON string literal (quotes and backslashes escaped, control characters as \u00XX).
std::string json_string(const std::string& s);

}  // namespace penumbra::detail
