#pragma once
// Scenario text for tests: a preset of data/scenarios/ read as it is, and in-place edits of it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace silosense::dem::testing {

// The text of data/scenarios/NAME.toml; a test fails when the file is missing.
inline std::string preset_text(const std::string& name) {
  const std::string path = std::string(SILOSENSE_SOURCE_DIR) + "/data/scenarios/" + name + ".toml";
  std::ifstream is(path);
  EXPECT_TRUE(is.good()) << "cannot read " << path;
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

// Replaces the first occurrence of `from`; a test fails when there is none (the preset changed).
inline void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos) << "\"" << from << "\" not found";
  text.replace(pos, from.size(), to);
}

}  // namespace silosense::dem::testing
