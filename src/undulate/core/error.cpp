#include "undulate/core/error.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace undulate {

std::string format_number(double value) {
  char text[40];
  // The shortest form that reads back as `value`, when it is short (a value typed by a user);
  // else 6 significant digits (a computed one).
  const char* end = std::to_chars(text, text + sizeof text, value).ptr;
  int digits = 0;
  for (const char* c = text; c != end && *c != 'e'; ++c) digits += (*c >= '0' && *c <= '9') ? 1 : 0;
  if (digits <= 10) return std::string(static_cast<const char*>(text), end);
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

void assertion_failed(const char* condition, const char* file, int line,
                      const std::string& message) {
  std::fprintf(stderr, "undulate: internal error: %s (%s) at %s:%d\n", message.c_str(), condition,
               file, line);
  std::abort();
}

}  // namespace undulate
