#include "silosense/io/version.h"

namespace silosense::io {
std::string version_string() { return std::string("silosense ") + SILOSENSE_VERSION; }
}  // namespace silosense::io
