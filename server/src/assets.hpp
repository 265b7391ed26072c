#pragma once
// The page's files, compiled into the program (server/embed_assets.cmake writes them):
// the server reads no file at run time.

#include <cstddef>

namespace vam::server {

struct Asset {
    const char* path;          ///< URL path, e.g. "/app.js"
    const char* content_type;
    const unsigned char* data;
    std::size_t size;
};

extern const Asset kAssets[];
extern const std::size_t kAssetCount;

}  // namespace vam::server
