#pragma once
// The leaderboard's web page (gnbench-server --http-port N), served with cpp-httplib: the page's
// own assets (server/web/assets, compiled into the binary: no file is read from the disk) and the
// same data as the Leaderboard gRPC service in protobuf's JSON mapping of its messages:
//   GET /api/suites                         ListSuitesResponse
//   GET /api/standings/SUITE/SPLIT          StandingsResponse
//   GET /api/submissions[?suite=&split=&owner=&active=true]  ListSubmissionsResponse
//   GET /api/submissions/ID                 GetSubmissionResponse
//   GET /api/submissions/ID/episodes/N.png  the episode's picture (public splits only)
//   GET /api/submissions/ID/episodes/N/replay  Replay: the episode with its trace (web_replay.cc)
//   GET /api/submissions/ID/episodes/N/map.png  the map the replay draws over (the area's)
//   GET /api/submissions/ID/episodes/N/depth/K.png  the depth preview of step K, rendered at its
//   pose GET /api/submissions/ID/failures         FailureGallery: the failed episodes and where
// A hidden split's episodes give none of these (403).
// An error is {"code": "NOT_FOUND", "message": "..."} with the matching HTTP status; any other path
// is 404. Reading only: submitting goes through gRPC (it needs a token).
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "server/leaderboard/submissions.h"
#include "server/web/connection_guards.h"

namespace httplib {
class Server;
}

namespace gnbench {

class WebServer {
 public:
  explicit WebServer(Submissions& submissions);
  ~WebServer();  // stops serving
  // Binds host:port (0: a free port) and serves on threads of its own (at most `threads`
  // connections at once); returns the bound port. Throws std::runtime_error when it cannot bind.
  // A connection holds a thread while it sends its request (cpp-httplib reads it blocking) and
  // while it is kept alive: `guards` bound both, and how many connections one address holds
  // (server/web/guarded_server.h). 64 threads, 3 s for the headers and 8 connections per address
  // leave the page answering beside 50 clients that trickle their headers.
  int Start(const std::string& host, int port, int threads = 64,
            const ConnectionGuards& guards = ConnectionGuards());
  void Stop();

 private:
  // The /api/ routes (the page's reads), and those of the replays (web_replay.cc).
  void AddApi(httplib::Server& svr);
  void AddReplayApi(httplib::Server& svr);
  struct CachedReplay;
  // The replay of episode `index` of submission `id`, kept for the depth frames that follow.
  grpc::Status Replay(const std::string& id, int index, std::shared_ptr<const CachedReplay>* out);
  Submissions& submissions_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::mutex cache_mu_;
  std::map<std::string, std::pair<uint64_t, std::string>> standings_json_;  // by suite/split
  std::mutex replay_mu_;
  std::map<std::string, std::shared_ptr<const CachedReplay>> replays_;  // by "ID/N", a few
  std::map<std::string, std::string> map_png_;                          // by area
};

}  // namespace gnbench
