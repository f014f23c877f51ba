#pragma once

// Reads a plot page back as its numbers: every drawn value's data-key and data-value
// (svg_plot.hpp), in the page's order, for tests comparing a page with its data.

#include <optional>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace graspmap::test {

struct DrawnValue {
  std::string key;
  std::optional<double> value;  ///< none for data-value="null"
};

inline std::vector<DrawnValue> drawn_values(const std::string& page) {
  static const std::regex pattern("data-key=\"([^\"]*)\" data-value=\"([^\"]*)\"");
  std::vector<DrawnValue> values;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), pattern);
       it != std::sregex_iterator(); ++it) {
    const std::string number = (*it)[2];
    values.push_back(
        {(*it)[1], number == "null" ? std::nullopt : std::optional<double>(std::stod(number))});
  }
  return values;
}

/// The drawn value of `key`; fails the test (and returns none) when there is not exactly one.
inline std::optional<double> drawn(const std::vector<DrawnValue>& values, const std::string& key,
                                   bool* found = nullptr) {
  std::optional<double> value;
  int hits = 0;
  for (const DrawnValue& v : values)
    if (v.key == key) {
      value = v.value;
      ++hits;
    }
  if (found) *found = hits == 1;
  return value;
}

/// A JSON number as the page should carry it: null stays none.
inline std::optional<double> json_number(const nlohmann::json& value) {
  return value.is_null() ? std::nullopt : std::optional<double>(value.get<double>());
}

}  // namespace graspmap::test
