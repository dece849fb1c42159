#pragma once
#include <string>

#include "silosense/io/toml_reader.h"

namespace silosense::app {
// `simulate` for a generic scenario (explicit particles and walls); returns the exit code.
int simulate_generic(const io::TomlDocument& doc, const std::string& output, int threads,
                     bool quiet);
}  // namespace silosense::app
