// read_points (io.h): plane points of a points file, exact.
#include "penumbra/io.h"

#include "penumbra/error.h"
#include "penumbra/limits.h"

#include "line_tokens.h"

#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace penumbra {

namespace {

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

Rational coordinate(const std::string& text, const std::string& where) {
  if (text.size() > limits::max_number_length)
    throw Error(Error_kind::bad_input, where + "a number of " + std::to_string(text.size()) + " characters (at most " +
                                           std::to_string(limits::max_number_length) + ")");
  Rational r;
  try {
    r = parse_rational(text);
  } catch (const Error& e) {  // bad input: the only error parse_rational throws
    throw Error(Error_kind::bad_input, where + e.what());
  }
  const Rational a = CGAL::abs(r);
  if (a > Rational(limits::max_coordinate) || (a != 0 && a < Rational(limits::min_coordinate)))
    throw Error(Error_kind::bad_input, where + "'" + text + "' is outside the coordinate range (0, or " +
                                           number_text(limits::min_coordinate) + " <= |x| <= " +
                                           number_text(limits::max_coordinate) + ")");
  return r;
}

}  // namespace

std::vector<Plane_point> read_points(std::istream& in, const std::string& source) {
  std::vector<Plane_point> out;
  for (const detail::Token_line& l : detail::token_lines(in, source)) {
    const std::string where = source + ":" + std::to_string(l.number) + ": ";
    if (l.tokens.size() != 2) throw Error(Error_kind::bad_input, where + "expected two numbers \"x y\"");
    Plane_point p;
    p.x = coordinate(l.tokens[0], where);
    p.y = coordinate(l.tokens[1], where);
    p.x_text = l.tokens[0];
    p.y_text = l.tokens[1];
    p.line = l.number;
    out.push_back(std::move(p));
  }
  if (in.bad()) throw Error(Error_kind::bad_input, source + ": read error");
  return out;
}

std::vector<Plane_point> read_points(const std::string& path) {
  if (path == "-") return read_points(std::cin, "<stdin>");
  if (path.find('\0') != std::string::npos) throw Error(Error_kind::bad_input, "a points file name contains a NUL byte");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Error_kind::bad_input, path + ": cannot open the points file");
  return read_points(in, path);
}

}  // namespace penumbra
