// ReadCloud(): the format from the extension (or the option), then its reader.

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "point_fields.h"
#include "readers.h"
#include "ros2_bag.h"

namespace slipnav::perception {
namespace {

// A rosbag2 folder: its metadata.yaml names the storage and the files of a split bag in order.
std::vector<std::string> Rosbag2Files(const std::filesystem::path& folder, std::string* storage_out) {
  const std::string meta = (folder / "metadata.yaml").string();
  YAML::Node info;
  try {
    info = YAML::LoadFile(meta)["rosbag2_bagfile_information"];
  } catch (const std::exception& e) {
    throw InputError(meta + ": not a readable rosbag2 metadata.yaml (" + e.what() + ")");
  }
  if (!info || !info.IsMap()) throw InputError(meta + ": no rosbag2_bagfile_information");
  std::string storage;
  std::vector<std::string> files;
  try {
    storage = info["storage_identifier"].as<std::string>("");
    for (const auto& f : info["relative_file_paths"]) files.push_back((folder / f.as<std::string>()).string());
  } catch (const std::exception& e) {
    throw InputError(meta + ": malformed storage_identifier or relative_file_paths (" + e.what() + ")");
  }
  if (storage != "mcap" && storage != "sqlite3")
    throw InputError(meta + ": storage '" + storage + "' (known: mcap, sqlite3)");
  if (files.empty()) throw InputError(meta + ": relative_file_paths lists no file");
  for (const auto& f : files)
    if (!std::filesystem::is_regular_file(f)) throw InputError(meta + ": lists " + f + ", which is missing");
  *storage_out = storage;
  return files;
}

// A cloud read as metres that spans more than a terrain does is likely in millimetres.
void WarnOfUnits(const std::string& path, const ReadOptions& options, ReadReport* r) {
  const Eigen::Vector3d extent = r->extent_m.sizes();
  if (options.metres_per_unit != 1.0 || r->extent_m.isEmpty() || extent.head<2>().maxCoeff() <= internal::kMillimetreCloudSpan_m)
    return;
  char text[160];
  std::snprintf(text, sizeof text, " spans %.0f x %.0f m: not in metres? give the units (--units mm|cm)", extent.x(),
                extent.y());
  r->warnings.push_back(path + text);
}

// A bag's window of time: 0 <= start_s < end_s.
void CheckWindow(const ReadOptions& o) {
  if (!(o.start_s >= 0.0) || !(o.end_s > o.start_s)) {
    char text[160];
    std::snprintf(text, sizeof text, "a bag's window needs 0 <= start < end (--start %g, --end %g)", o.start_s, o.end_s);
    throw std::invalid_argument(text);
  }
}

}  // namespace

Cloud ReadCloud(const std::string& path, const ReadOptions& options, ReadReport* report) {
  ReadReport local;
  ReadReport* r = report ? report : &local;
  *r = ReadReport{};
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) {
    if (!std::filesystem::exists(std::filesystem::path(path) / "metadata.yaml", ec))
      throw InputError(path + ": is a directory, not a cloud file (nor a ROS 2 bag folder with a metadata.yaml)");
    CheckWindow(options);
    std::string storage;
    const std::vector<std::string> files = Rosbag2Files(path, &storage);
    Cloud cloud = internal::ReadRos2Bag(files, storage, options, r);
    cloud.origin_m = r->origin_m;
    WarnOfUnits(path, options, r);
    return cloud;
  }
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(path + ": the file is empty (0 bytes)");
  std::string format = options.format;
  if (format.empty()) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".pcd") format = "pcd";
    else if (ext == ".ply") format = "ply";
    else if (ext == ".txt" || ext == ".csv" || ext == ".xyz" || ext == ".pts") format = "text";
    else if (ext == ".bag") format = "bag";
    else if (ext == ".mcap") format = "mcap";
    else if (ext == ".db3") format = "sqlite3";
    else
      throw InputError(path + ": unknown cloud format '" + ext +
                       "' (known: .pcd, .ply, .txt/.csv/.xyz/.pts text, .bag, .mcap, .db3 or a ROS 2 bag folder; or name "
                       "the format)");
  }
  if (format == "bag" || format == "mcap" || format == "sqlite3") CheckWindow(options);
  Cloud cloud;
  if (format == "pcd") cloud = internal::ReadPcd(path, options, r);
  else if (format == "ply") cloud = internal::ReadPly(path, options, r);
  else if (format == "text") cloud = internal::ReadText(path, options, r);
  else if (format == "bag") cloud = internal::ReadBag(path, options, r);
  else if (format == "mcap" || format == "sqlite3") cloud = internal::ReadRos2Bag({path}, format, options, r);
  else throw InputError(path + ": unknown format '" + format + "' (known: pcd, ply, text, bag, mcap, sqlite3)");
  cloud.origin_m = r->origin_m;
  WarnOfUnits(path, options, r);
  return cloud;
}

}  // namespace slipnav::perception
