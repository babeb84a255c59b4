#pragma once
// Files for tests: reading a whole file, and a fresh directory per test.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace swarm::testing {

/// A file's whole text ("" if it does not exist), e.g. a child's log.
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// How many times `needle` occurs in `text` (non-overlapping), e.g. a log line.
inline std::size_t Occurrences(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size()))
    ++n;
  return n;
}

/// A fresh, empty temporary directory for one test (child logs are appended: keep them fresh).
inline std::filesystem::path TestDir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("swarm_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace swarm::testing
