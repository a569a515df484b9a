#pragma once
// The replay's script and style (server/replay/assets), compiled in by cmake/embed_assets.cmake:
// the page serves them (/replay.js, /replay.css) and the offline HTML inlines them.
#include <cstddef>

namespace gnbench {

struct ReplayAsset {
  const char* path;  // "/replay.js"
  const char* type;
  const unsigned char* data;
  size_t size;
};
extern const ReplayAsset kReplayAssets[];
extern const size_t kReplayAssetsCount;

}  // namespace gnbench
