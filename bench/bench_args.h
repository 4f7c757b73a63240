// Strict parsing of a bench program's positional arguments. `atoi("--flag")` is 0, so a mistyped
// argument used to run zero rounds and print a figure of nothing; here a value that is not a
// number of the expected kind stops the program (exit 2) with the argument's name and the text.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace arl::bench {

// A whole number >= min, or exit 2 with "PROGRAM: WHAT must be a whole number >= MIN, got 'TEXT'".
inline long wholeNumber(const char* program, const char* what, const char* text, long min) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0 || v < min) {
    std::fprintf(stderr, "%s: %s must be a whole number >= %ld, got '%s'\n", program, what, min,
                 text);
    std::exit(2);
  }
  return v;
}

// A finite real number, or exit 2 naming WHAT and the text.
inline double realNumber(const char* program, const char* what, const char* text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || v != v) {
    std::fprintf(stderr, "%s: %s must be a number, got '%s'\n", program, what, text);
    std::exit(2);
  }
  return v;
}

}  // namespace arl::bench
