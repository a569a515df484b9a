#include "server/web/web_server.h"

#include <httplib.h>

#include <cstring>

#include "server/replay/replay_assets.h"
#include "server/web/guarded_server.h"
#include "server/web/http_replies.h"

namespace gnbench {

// The page's files (server/web/assets), generated into web_assets.cc by embed.cmake.
struct WebAsset {
  const char* path;
  const char* type;
  const unsigned char* data;
  size_t size;
};
extern const WebAsset kWebAssets[];
extern const size_t kWebAssetsCount;

WebServer::WebServer(Submissions& submissions) : submissions_(submissions) {}

WebServer::~WebServer() { Stop(); }

int WebServer::Start(const std::string& host, int port, int threads,
                     const ConnectionGuards& guards) {
  auto guarded = std::make_unique<GuardedServer>(guards);
  GuardedServer* listener = guarded.get();
  server_ = std::move(guarded);
  httplib::Server& svr = *server_;
  svr.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  svr.set_payload_max_length(64 * 1024);
  for (size_t i = 0; i < kReplayAssetsCount; ++i) {
    const ReplayAsset& a = kReplayAssets[i];
    svr.Get(a.path, [a](const httplib::Request&, httplib::Response& res) {
      res.set_content(reinterpret_cast<const char*>(a.data), a.size, a.type);
    });
  }
  for (size_t i = 0; i < kWebAssetsCount; ++i) {
    const WebAsset& a = kWebAssets[i];
    const std::string path = std::strcmp(a.path, "/index.html") == 0 ? "/" : a.path;
    svr.Get(path, [a](const httplib::Request&, httplib::Response& res) {
      res.set_content(reinterpret_cast<const char*>(a.data), a.size, a.type);
    });
  }
  AddApi(svr);
  AddReplayApi(svr);
  svr.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.status == 404 && res.body.empty()) {
      const std::string shown = req.path.size() > 100 ? req.path.substr(0, 100) + "..." : req.path;
      Error(res, grpc::StatusCode::NOT_FOUND,
            "path: no page or API call at " + shown + " (the API is under /api/)");
    }
  });
  const int bound =
      port == 0 ? svr.bind_to_any_port(host) : (svr.bind_to_port(host, port) ? port : -1);
  if (bound <= 0) {
    server_.reset();
    throw std::runtime_error("--http-port: cannot listen on " + host + ":" + std::to_string(port));
  }
  listener->SetBacklog(512);
  thread_ = std::thread([&svr] { svr.listen_after_bind(); });
  return bound;
}

void WebServer::AddApi(httplib::Server& svr) {
  svr.Get("/api/suites", [this](const httplib::Request&, httplib::Response& res) {
    Json(res, submissions_.ListSuites());
  });
  // Strict routes: a name or id of its own alphabet (what suites, splits and jobs are named with),
  // so that "ID%00.png" or "ID.json" answer 404 instead of reaching a lookup that may stop at a
  // NUL.
  svr.Get(R"(/api/standings/([A-Za-z0-9._-]{1,100})/([A-Za-z0-9._-]{1,100}))",
          [this](const httplib::Request& req, httplib::Response& res) {
            // The JSON of 500 rows costs more than building them: kept until a job ends.
            const std::string key = req.matches[1].str() + "/" + req.matches[2].str();
            const uint64_t generation = submissions_.Generation();
            {
              std::lock_guard<std::mutex> lock(cache_mu_);
              if (auto it = standings_json_.find(key);
                  it != standings_json_.end() && it->second.first == generation) {
                res.set_header("Cache-Control", "no-store");
                res.set_content(it->second.second, "application/json");
                return;
              }
            }
            proto::StandingsRequest q;
            q.set_suite(req.matches[1]);
            q.set_split(req.matches[2]);
            proto::StandingsResponse r;
            Reply(res, submissions_.Standings(q, &r), r);
            if (res.status == 200 || res.status == -1) {
              std::lock_guard<std::mutex> lock(cache_mu_);
              if (standings_json_.size() > 64) standings_json_.clear();
              standings_json_[key] = {generation, res.body};
            }
          });
  svr.Get("/api/submissions", [this](const httplib::Request& req, httplib::Response& res) {
    proto::ListSubmissionsRequest q;
    q.set_suite(req.get_param_value("suite"));
    q.set_split(req.get_param_value("split"));
    q.set_owner(req.get_param_value("owner"));
    q.set_active(req.get_param_value("active") == "true");
    proto::ListSubmissionsResponse r;
    Reply(res, submissions_.List(q, &r), r);
  });
  svr.Get(R"(/api/submissions/([A-Za-z0-9_-]{1,100}))",
          [this](const httplib::Request& req, httplib::Response& res) {
            proto::GetSubmissionResponse r;
            Reply(res, submissions_.Get(req.matches[1], &r), r);
          });
  svr.Get(R"(/api/submissions/([A-Za-z0-9_-]{1,100})/episodes/([0-9]{1,9})\.png)",
          [this](const httplib::Request& req, httplib::Response& res) {
            std::string png;
            const grpc::Status s =
                submissions_.EpisodePicture(req.matches[1], std::stoi(req.matches[2]), &png);
            if (!s.ok()) return Error(res, s.error_code(), s.error_message());
            res.set_header("Cache-Control", "max-age=3600");
            res.set_content(png, "image/png");
          });
}

void WebServer::Stop() {
  if (!server_) return;
  server_->stop();
  if (thread_.joinable()) thread_.join();
  server_.reset();
}

}  // namespace gnbench
