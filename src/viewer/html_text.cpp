#include "html_text.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

namespace graspmap {

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string display_number(double value) {
  if (!std::isfinite(value)) return "-";
  char text[32];
  const double magnitude = std::abs(value);
  if (magnitude >= 1e4 || (value != 0.0 && magnitude < 1e-3)) {
    // JavaScript's toExponential(3) writes "1.234e+4", C "1.234e+04".
    std::snprintf(text, sizeof text, "%.3e", value);
    std::string s = text;
    const auto e = s.find('e');
    std::string mantissa = s.substr(0, e + 1);
    const char sign = s[e + 1];
    const int exponent = std::atoi(s.c_str() + e + 2);
    return mantissa + sign + std::to_string(exponent);
  }
  // %.4g gives no exponent in [1e-3, 1e4) and, like Number(x.toPrecision(4)), no trailing zeros.
  std::snprintf(text, sizeof text, "%.4g", value);
  return text == std::string("-0") ? "0" : text;
}

std::string exact_number(double value) {
  return std::isfinite(value) ? nlohmann::json(value).dump() : "null";
}

}  // namespace graspmap
