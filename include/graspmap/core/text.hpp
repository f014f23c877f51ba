#pragma once

// Text that comes from input files and ends up in JSON output or error messages: JSON needs
// valid UTF-8 (the JSON writer throws on anything else), and a message must stay one printable
// line.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace graspmap {

/// The offset of the first byte that is not part of well-formed UTF-8 (overlong forms,
/// surrogates and code points above U+10FFFF included), or nullopt when the text is valid.
std::optional<std::size_t> invalid_utf8_offset(std::string_view text);

/// `text` made safe for a one-line message: control characters and bytes outside printable
/// ASCII become '?', and more than `max_length` characters are cut with "...".
std::string printable(std::string_view text, std::size_t max_length = 300);

}  // namespace graspmap
