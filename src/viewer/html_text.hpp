#pragma once

// Text in the pages the viewer module writes (the 3-D viewer and the plots): escaping and the
// two ways a number appears, for a person and exactly.

#include <string>
#include <string_view>

namespace graspmap {

/// `text` safe inside HTML/SVG text and double-quoted attribute values.
std::string html_escape(std::string_view text);

/// A number for a person, as the viewer's script writes them (viewer.js `format`): 4 significant
/// digits, exponential (3 decimals) at or above 1e4 and below 1e-3; "-" for NaN or infinity.
/// (An exact tie, such as 12345 to 4 digits, may round the other way than JavaScript's.)
std::string display_number(double value);

/// The shortest text that reads back as exactly `value` (JSON's number); "null" for NaN and
/// infinities. Pages carry it in data-value attributes so a test can compare them with the data.
std::string exact_number(double value);

}  // namespace graspmap
