#pragma once

#include <cstddef>
#include <string>

namespace graspmap {

/// RFC 4648 base64 (standard alphabet, '=' padding) of `size` bytes: how the viewer page carries
/// typed arrays (the browser decodes with atob).
std::string base64_encode(const void* data, std::size_t size);

}  // namespace graspmap
