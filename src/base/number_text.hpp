#pragma once
// Numbers as text: the one formatter of reals for every layer (config YAML, messages, CSV,
// extended XYZ). Shortest form that reads back to the same double (std::to_chars), so a value
// written and read again is the same bits.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace edbd {

enum class RealStyle {
  plain,  // std::to_chars: "1", "0.74", "1e-300", "inf", "-inf", "nan" (CSV, XYZ, range texts)
  yaml,   // a YAML real: "1.0" (integral values keep a point), "1e-300", ".inf", "-.inf", ".nan"
};

inline void append_real(std::string& out, double x, RealStyle style) {
  if (style == RealStyle::yaml) {
    if (std::isnan(x)) {
      out += ".nan";
      return;
    }
    if (std::isinf(x)) {
      out += x > 0 ? ".inf" : "-.inf";
      return;
    }
  }
  char buf[32];  // the longest shortest double, "-2.2250738585072014e-308", has 24 characters
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  const std::string::size_type start = out.size();
  out.append(buf, ec == std::errc() ? end : buf);
  // Keep reals recognisable as reals in YAML ("1" -> "1.0"); exponents stay as they are.
  if (style == RealStyle::yaml && out.find_first_of(".eE", start) == std::string::npos) out += ".0";
}

inline std::string format_real(double x, RealStyle style = RealStyle::yaml) {
  std::string s;
  append_real(s, x, style);
  return s;
}

// A size in bytes for messages, in binary units with one decimal above the bytes ("300.0 KiB",
// "2.7 TiB"): disk space and memory.
inline std::string byte_text(double bytes) {
  static const char* const units[] = {"KiB", "MiB", "GiB", "TiB", "PiB"};
  if (bytes < 1024.0) return std::to_string(static_cast<long long>(bytes)) + " bytes";
  int u = 0;
  for (bytes /= 1024.0; bytes >= 1024.0 && u < 4; bytes /= 1024.0) ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %s", bytes, units[u]);
  return buf;
}

}  // namespace edbd
