#include "server/service/handlers/film_handler.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "server/jobs/job_episodes.h"
#include "server/leaderboard/submissions.h"
#include "server/replay/film.h"
#include "server/replay/replay_data.h"

namespace gnbench {

namespace {

constexpr size_t kChunk = 1 << 20;

// Who may film `info`'s episodes: anyone for a public submission, else its reader.
grpc::Status AuthorizeFilm(const ServiceContext& ctx, const Caller& caller,
                           const proto::JobInfo& info) {
  if (!info.suite().empty() && ctx.submissions && ctx.submissions->Hidden(info)) {
    return {grpc::StatusCode::PERMISSION_DENIED,
            "job: " + info.id() + " ran on a hidden split: no films of its episodes"};
  }
  if (!info.suite().empty()) return grpc::Status::OK;
  std::string reader;
  return AuthorizeRead(ctx, caller, &info, &reader);
}

// The film's bytes, made in a temporary file (the mp4 muxer writes its index at the end).
std::string FilmBytes(const proto::Replay& replay, const Area& area,
                      const std::shared_ptr<const CompiledScene>& scene, double speed,
                      FilmInfo* info) {
  static std::atomic<int> counter{0};
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("gnbench-film-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".mp4");
  FilmOptions options;
  if (speed > 0) options.speed = speed;
  try {
    *info = WriteFilm(path.string(), replay, ReplayMap(area), scene, options);
  } catch (...) {
    std::filesystem::remove(path);
    throw;
  }
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  return bytes;
}

}  // namespace

grpc::Status HandleGetFilm(const ServiceContext& ctx, const Caller& caller,
                           const proto::FilmRequest& request,
                           const std::function<bool(const proto::FilmChunk&)>& write) {
  if (request.job().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "job: empty"};
  if (request.index() < 0) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "index: " + std::to_string(request.index()) + " is not an episode index"};
  }
  if (request.speed() < 0 || request.speed() > 1000) {
    return {grpc::StatusCode::INVALID_ARGUMENT,
            "speed: " + std::to_string(request.speed()) + " is not in [0, 1000] (0: real time)"};
  }
  std::shared_ptr<Job> job;
  if (grpc::Status s = ctx.jobs.Find(request.job(), &job); !s.ok()) return s;
  const proto::JobInfo info = ctx.jobs.Snapshot(job).job();
  if (grpc::Status s = AuthorizeFilm(ctx, caller, info); !s.ok()) return s;
  std::vector<StoredEpisode> episodes;
  if (grpc::Status s =
          LoadStoredEpisodes(ctx.jobs, ctx.areas, ctx.limits, info, request.index(), &episodes);
      !s.ok())
    return s;
  const StoredEpisode& e = episodes.front();
  if (ctx.areas.IsHidden(e.area->name)) {
    return {grpc::StatusCode::PERMISSION_DENIED,
            "area: '" + e.area->name + "' is a hidden area: no films of it"};
  }
  if (e.episode.trace_size() == 0) {
    return {grpc::StatusCode::NOT_FOUND,
            "index: episode " + std::to_string(request.index()) + " never ran (no trace)"};
  }
  FilmInfo film;
  std::string bytes;
  try {
    proto::Replay replay = BuildReplay(*e.area, e.task, e.episode);
    replay.set_job(info.id());
    bytes = FilmBytes(replay, *e.area, ctx.areas.Scene(e.area->name), request.speed(), &film);
  } catch (const std::exception& err) {
    return {grpc::StatusCode::INTERNAL, std::string("film: ") + err.what()};
  }
  for (size_t at = 0; at < bytes.size() || at == 0; at += kChunk) {
    proto::FilmChunk chunk;
    chunk.set_data(bytes.substr(at, kChunk));
    if (at == 0) {
      chunk.set_frames(film.frames);
      chunk.set_width(film.width);
      chunk.set_height(film.height);
    }
    if (!write(chunk)) return {grpc::StatusCode::CANCELLED, "the client went away"};
  }
  return grpc::Status::OK;
}

}  // namespace gnbench
