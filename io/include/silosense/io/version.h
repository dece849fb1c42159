#pragma once
#include <string>

namespace silosense::io {
// "silosense 0.1.0", written into every output file.
std::string version_string();
}  // namespace silosense::io
