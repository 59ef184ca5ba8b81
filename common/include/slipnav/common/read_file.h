#pragma once
/// @file
/// Reading a whole file, for the text formats (JSON, YAML) that are parsed from memory.

#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "slipnav/common/errors.h"

namespace slipnav {

/// The file's bytes. @throws DataError "<path>: cannot open[ <what>]" when it cannot be opened.
inline std::string ReadFileToString(const std::string& path, std::string_view what = {}) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open" + (what.empty() ? "" : " " + std::string(what)));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace slipnav
