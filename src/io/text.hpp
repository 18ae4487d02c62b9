#pragma once
// Numbers as text in the shortest form that reads back to the same double.
#include <charconv>
#include <string>

namespace edbd::io {

inline void append_shortest(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

}  // namespace edbd::io
