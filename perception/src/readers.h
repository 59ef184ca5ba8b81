#pragma once
// The format readers behind ReadCloud().

#include <string>
#include <vector>

#include "slipnav/perception/cloud.h"

namespace slipnav::perception::internal {

Cloud ReadPcd(const std::string& path, const ReadOptions& opt, ReadReport* report);
Cloud ReadPly(const std::string& path, const ReadOptions& opt, ReadReport* report);
Cloud ReadText(const std::string& path, const ReadOptions& opt, ReadReport* report);
Cloud ReadBag(const std::string& path, const ReadOptions& opt, ReadReport* report);

}  // namespace slipnav::perception::internal
