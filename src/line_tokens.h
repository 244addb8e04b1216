// line_tokens.h (private) -- the line tokenizer of penumbra's line-based text inputs (points
// files, ASCII OFF/OBJ meshes): lines split on white space, '#' to the end of a line a comment,
// blank lines skipped. A NUL byte is an error (a text file has none; reading past it silently
// would truncate the input).
#pragma once

#include "penumbra/error.h"

#include <istream>
#include <sstream>
#include <string>
#include <vector>

namespace penumbra::detail {

struct Token_line {
  int number = 0;  // from 1
  std::vector<std::string> tokens;  // never empty
};

// The non-empty lines of `in`. Throws a bad-input Error "SOURCE:LINE: the file contains a NUL
// byte" for a NUL byte.
inline std::vector<Token_line> token_lines(std::istream& in, const std::string& source) {
  std::vector<Token_line> out;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (line.find('\0') != std::string::npos)
      throw Error(Error_kind::bad_input, source + ":" + std::to_string(no) + ": the file contains a NUL byte");
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    Token_line t;
    t.number = no;
    for (std::string s; ls >> s;) t.tokens.push_back(std::move(s));
    if (!t.tokens.empty()) out.push_back(std::move(t));
  }
  return out;
}

}  // namespace penumbra::detail
