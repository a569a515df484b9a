#include "server/cli/eval_replays.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "server/jobs/episode_codec.h"
#include "server/replay/film.h"
#include "server/replay/offline_html.h"
#include "server/replay/replay_data.h"

namespace gnbench {

namespace fs = std::filesystem;

namespace {

// Calls `work(i)` for every i < n on `workers` threads.
template <typename Work>
void ForEach(int n, int workers, const Work& work) {
  std::atomic<int> next{0};
  std::vector<std::thread> threads;
  std::exception_ptr error;
  std::mutex error_mu;
  for (int t = 0; t < std::max(1, std::min(workers, n)); ++t) {
    threads.emplace_back([&] {
      for (int i = next++; i < n; i = next++) {
        try {
          work(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mu);
          if (!error) error = std::current_exception();
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

void WriteReplays(const std::string& out_dir, const Area& area,
                  const std::shared_ptr<const CompiledScene>& scene,
                  const std::vector<NavTask>& tasks, const std::vector<EpisodeRecord>& records,
                  const ReplayOutputs& outputs) {
  if (!outputs.video && !outputs.html) return;
  std::vector<size_t> ran;
  std::vector<proto::Replay> replays;
  for (size_t i = 0; i < records.size(); ++i) {
    if (records[i].trace.empty()) continue;
    ran.push_back(i);
    replays.push_back(BuildReplay(area, tasks[i], EncodeEpisode(records[i], static_cast<int>(i))));
  }
  const RgbImage map = ReplayMap(area);
  const int n = static_cast<int>(ran.size());
  if (outputs.video) {
    fs::create_directories(fs::path(out_dir) / "videos");
    FilmOptions options;
    options.speed = outputs.video_speed;
    std::vector<double> seconds(n);  // each film's, on its thread
    ForEach(n, outputs.workers, [&](int j) {
      const auto start = std::chrono::steady_clock::now();
      const std::string name = "episode_" + std::to_string(tasks[ran[j]].id) + ".mp4";
      WriteFilm((fs::path(out_dir) / "videos" / name).string(), replays[j], map, scene, options);
      seconds[j] = Seconds(start);
    });
    double episodes = 0, films = 0;
    for (size_t i : ran) episodes += records[i].wall_time;
    for (double s : seconds) films += s;
    std::printf("films: %d in videos/ (%.0f fps, %dx%d); %.3f s of films per second of episodes\n",
                n, 5 * outputs.video_speed, kFilmWidth, kFilmHeight,
                episodes > 0 ? films / episodes : 0.0);
  }
  if (outputs.html) {
    std::vector<OfflineEpisode> episodes(n);
    CameraSpec small;
    small.width = kOfflinePreviewWidth;
    small.height = kOfflinePreviewHeight;
    ForEach(n, outputs.workers, [&](int j) {
      episodes[j].replay = replays[j];
      for (const proto::StepResult& s : replays[j].episode().trace()) {
        episodes[j].previews.push_back(
            DepthPreviewAt(scene, Pose2{s.pose().x(), s.pose().y(), s.pose().yaw()}, small));
      }
    });
    const std::string title =
        (records.empty() ? std::string() : records.front().agent) + " on " + area.name;
    const std::string html = OfflineHtml(title, {{area.name, map}}, episodes);
    const fs::path path = fs::path(out_dir) / "index.html";
    std::ofstream(path, std::ios::binary) << html;
    std::printf("replays: %s, %.1f kB (%.1f kB per episode)\n", path.c_str(), html.size() / 1e3,
                n ? html.size() / 1e3 / n : 0.0);
  }
}

}  // namespace gnbench
