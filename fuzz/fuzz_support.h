#pragma once
// Helpers shared by the fuzz targets: the readers that take a path get the input as a file.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace slipnav::fuzz {

// Writes the input to one file per process (in /dev/shm where it exists: no disk traffic) and
// returns its path. The extension matters to readers that dispatch on it.
inline std::string InputFile(const std::uint8_t* data, std::size_t size, std::string_view extension) {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    return std::filesystem::is_directory("/dev/shm") ? std::string("/dev/shm") : std::string(tmp ? tmp : "/tmp");
  }();
  const std::string path = dir + "/slipnav_fuzz_" + std::to_string(::getpid()) + std::string(extension);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  f.close();
  if (!f) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A property every reader promises: violated = a bug, reported as a crash.
inline void Require(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
    std::abort();
  }
}

}  // namespace slipnav::fuzz
