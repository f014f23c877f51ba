#include "graspmap/bench/paper_figures.hpp"

#include <cmath>
#include <map>

#include "graspmap/mesh/builtin_objects.hpp"

namespace graspmap {

double positive_ratio(double numerator, double denominator) {
  const bool valid = numerator > 0.0 && denominator > 0.0 && std::isfinite(numerator) &&
                     std::isfinite(denominator);
  return valid ? numerator / denominator : 0.0;
}

double PaperFigures::speedup() const {
  return positive_ratio(original_ms, improved_ms);
}

double PaperFigures::quality_ratio() const {
  return positive_ratio(improved_quality, original_quality);
}

bool paper_table1(const std::string& object, PaperFigures& figures) {
  static const std::map<std::string, PaperFigures> table = {{"sphere", {22, 0.59, 26, 0.575}},
                                                            {"banana", {17, 0.09, 24, 0.098}},
                                                            {"martini", {75, 0.085, 35, 0.1}},
                                                            {"mug", {119, 0.127, 21, 0.164}}};
  const auto it = table.find(object);
  if (it == table.end()) return false;
  figures = it->second;
  return true;
}

bool paper_table2(const std::string& object, PaperFigures& figures) {
  static const std::map<std::string, PaperFigures> table = {{"sphere", {120, 0.58, 95, 0.576}},
                                                            {"banana", {91, 0.067, 94, 0.074}},
                                                            {"martini", {306, 0.075, 158, 0.084}},
                                                            {"mug", {395, 0.130, 68, 0.157}}};
  const auto it = table.find(object);
  if (it == table.end()) return false;
  figures = it->second;
  return true;
}

const std::vector<std::string>& paper_objects() {
  static const std::vector<std::string> objects = [] {
    std::vector<std::string> names;
    PaperFigures figures{};
    for (const std::string& name : builtin_object_names())
      if (paper_table1(name, figures)) names.push_back(name);
    return names;
  }();
  return objects;
}

}  // namespace graspmap
