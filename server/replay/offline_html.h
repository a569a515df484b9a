#pragma once
// gnbench-eval --html: one index.html beside the report that replays every episode of the run with
// no server and no network: the replay's script and style (server/replay/assets), the replays, one
// map picture per area and each episode's depth as 80x60 previews, on a sheet of 20 a row.
#include <string>
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/area/image_io.h"

namespace gnbench {

inline constexpr int kOfflinePreviewWidth = 80;
inline constexpr int kOfflinePreviewHeight = 60;
inline constexpr int kOfflineSheetColumns = 20;

struct OfflineEpisode {
  proto::Replay replay;
  std::vector<RgbImage> previews;  // one per step, kOfflinePreviewWidth x kOfflinePreviewHeight
};

// The page: `title` as its heading, the maps by area name (ReplayMap), the episodes in order.
std::string OfflineHtml(const std::string& title,
                        const std::vector<std::pair<std::string, RgbImage>>& maps,
                        const std::vector<OfflineEpisode>& episodes);

}  // namespace gnbench
