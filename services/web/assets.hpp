#pragma once

#include <map>
#include <string>

namespace shipauto::web {

struct Asset {
  std::string content_type;
  std::string body;
};

// The page's files, embedded at build time (embed_assets.cmake), by URL path ("/app.js").
const std::map<std::string, Asset>& assets();

}  // namespace shipauto::web
