// The replays' routes of the page (web_server.h lists them): the episode with its trace, the map,
// each step's depth rendered at its recorded pose, and the failure gallery. Public splits only:
// Submissions::PublicEpisodes refuses a hidden split's episodes (403).
// clang-format off
#include "server/web/web_server.h"  // before cpp-httplib, whose macros break Eigen's headers
// clang-format on
#include <httplib.h>

#include "server/replay/replay_data.h"
#include "server/web/http_replies.h"

namespace gnbench {

struct WebServer::CachedReplay {
  proto::Replay replay;
  const Area* area = nullptr;
};

namespace {

constexpr size_t kCachedReplays = 16;
constexpr char kId[] = "([A-Za-z0-9_-]{1,100})";
constexpr char kIndex[] = "([0-9]{1,9})";

void Png(httplib::Response& res, const std::string& png) {
  res.set_header("Cache-Control", "max-age=3600");
  res.set_content(png, "image/png");
}

}  // namespace

grpc::Status WebServer::Replay(const std::string& id, int index,
                               std::shared_ptr<const CachedReplay>* out) {
  const std::string key = id + "/" + std::to_string(index);
  {
    std::lock_guard<std::mutex> lock(replay_mu_);
    if (auto it = replays_.find(key); it != replays_.end()) {
      *out = it->second;
      return grpc::Status::OK;
    }
  }
  std::vector<StoredEpisode> episodes;
  if (grpc::Status s = submissions_.PublicEpisodes(id, index, &episodes); !s.ok()) return s;
  const StoredEpisode& e = episodes.front();
  if (e.episode.trace_size() == 0)
    return {grpc::StatusCode::NOT_FOUND, "episode: " + std::to_string(index) + " never ran"};
  auto cached = std::make_shared<CachedReplay>();
  try {
    cached->replay = BuildReplay(*e.area, e.task, e.episode);
  } catch (const std::invalid_argument& err) {
    return {grpc::StatusCode::FAILED_PRECONDITION, "id: " + id + ": " + err.what()};
  }
  cached->replay.set_job(id);
  cached->area = e.area;
  std::lock_guard<std::mutex> lock(replay_mu_);
  if (replays_.size() >= kCachedReplays) replays_.clear();
  replays_[key] = cached;
  *out = std::move(cached);
  return grpc::Status::OK;
}

void WebServer::AddReplayApi(httplib::Server& svr) {
  const std::string episode = std::string("/api/submissions/") + kId + "/episodes/" + kIndex;
  svr.Get(episode + "/replay", [this](const httplib::Request& req, httplib::Response& res) {
    std::shared_ptr<const CachedReplay> r;
    const grpc::Status s = Replay(req.matches[1], std::stoi(req.matches[2]), &r);
    if (!s.ok()) return Error(res, s.error_code(), s.error_message());
    Json(res, r->replay);
  });
  svr.Get(episode + "/map\\.png", [this](const httplib::Request& req, httplib::Response& res) {
    std::shared_ptr<const CachedReplay> r;
    const grpc::Status s = Replay(req.matches[1], std::stoi(req.matches[2]), &r);
    if (!s.ok()) return Error(res, s.error_code(), s.error_message());
    std::string png;
    {
      std::lock_guard<std::mutex> lock(replay_mu_);
      png = map_png_[r->area->name];
    }
    if (png.empty()) {
      png = EncodePngRgb(ReplayMap(*r->area));
      std::lock_guard<std::mutex> lock(replay_mu_);
      map_png_[r->area->name] = png;
    }
    Png(res, png);
  });
  svr.Get(episode + "/depth/" + kIndex + "\\.png",
          [this](const httplib::Request& req, httplib::Response& res) {
            std::shared_ptr<const CachedReplay> r;
            const grpc::Status s = Replay(req.matches[1], std::stoi(req.matches[2]), &r);
            if (!s.ok()) return Error(res, s.error_code(), s.error_message());
            const int k = std::stoi(req.matches[3]);
            const auto& trace = r->replay.episode().trace();
            if (k >= trace.size()) {
              return Error(res, grpc::StatusCode::NOT_FOUND,
                           "step: " + std::to_string(k) + " is not in 0.." +
                               std::to_string(trace.size() - 1));
            }
            const proto::Pose2& p = trace[k].pose();
            Png(res, EncodePngRgb(DepthPreviewAt(submissions_.areas().Scene(r->area->name),
                                                 Pose2{p.x(), p.y(), p.yaw()})));
          });
  svr.Get(std::string("/api/submissions/") + kId + "/failures",
          [this](const httplib::Request& req, httplib::Response& res) {
            std::vector<StoredEpisode> episodes;
            const grpc::Status s = submissions_.PublicEpisodes(req.matches[1], -1, &episodes);
            if (!s.ok()) return Error(res, s.error_code(), s.error_message());
            proto::FailureGallery gallery;
            gallery.set_job(req.matches[1]);
            for (const StoredEpisode& e : episodes) {
              if (e.episode.outcome() == "success") continue;
              proto::FailedEpisode* f = gallery.add_failures();
              try {
                *f = FailureOf(BuildReplay(*e.area, e.task, e.episode));
              } catch (const std::invalid_argument&) {  // a task that never resolved
                f->set_index(e.episode.index());
                f->set_task_id(e.episode.task_id());
                f->set_area(e.episode.area());
                f->set_outcome(e.episode.outcome());
                f->set_reason(e.episode.reason());
              }
              if (e.episode.trace_size() == 0) f->set_step(-1);
            }
            Json(res, gallery);
          });
}

}  // namespace gnbench
