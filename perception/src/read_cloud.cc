// ReadCloud(): the format from the extension (or the option), then its reader.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "readers.h"

namespace slipnav::perception {

Cloud ReadCloud(const std::string& path, const ReadOptions& options, ReadReport* report) {
  ReadReport local;
  ReadReport* r = report ? report : &local;
  *r = ReadReport{};
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a cloud file");
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(path + ": the file is empty (0 bytes)");
  std::string format = options.format;
  if (format.empty()) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".pcd") format = "pcd";
    else if (ext == ".ply") format = "ply";
    else if (ext == ".txt" || ext == ".csv" || ext == ".xyz" || ext == ".pts") format = "text";
    else if (ext == ".bag") format = "bag";
    else
      throw InputError(path + ": unknown cloud format '" + ext +
                       "' (known: .pcd, .ply, .txt/.csv/.xyz/.pts text, .bag; or name the format)");
  }
  Cloud cloud;
  if (format == "pcd") cloud = internal::ReadPcd(path, options, r);
  else if (format == "ply") cloud = internal::ReadPly(path, options, r);
  else if (format == "text") cloud = internal::ReadText(path, options, r);
  else if (format == "bag") cloud = internal::ReadBag(path, options, r);
  else throw InputError(path + ": unknown format '" + format + "' (known: pcd, ply, text, bag)");
  cloud.origin_m = r->origin_m;
  return cloud;
}

}  // namespace slipnav::perception
