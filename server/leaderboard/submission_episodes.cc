// Submissions: a public submission's stored episodes, for its pictures, replays and gallery.
#include "server/eval/plots.h"
#include "server/jobs/episode_codec.h"
#include "server/jobs/quote.h"
#include "server/leaderboard/submissions.h"

namespace gnbench {

grpc::Status Submissions::PublicEpisodes(const std::string& id, int index,
                                         std::vector<StoredEpisode>* out) {
  std::shared_ptr<Job> job;
  if (grpc::Status s = jobs_.Find(id, &job); !s.ok()) return s;
  const proto::JobInfo info = jobs_.Snapshot(job).job();
  if (info.suite().empty())
    return {grpc::StatusCode::NOT_FOUND, "id: " + Quote(id) + " is a job, not a submission"};
  if (Hidden(info)) {
    return {grpc::StatusCode::PERMISSION_DENIED,
            "id: " + id + " ran on a hidden split: no episode pictures, replays or traces"};
  }
  if (info.state() != proto::JOB_DONE) {
    return {grpc::StatusCode::FAILED_PRECONDITION, "id: " + id + " has not finished (" +
                                                       std::to_string(info.done()) + "/" +
                                                       std::to_string(info.total()) + " episodes)"};
  }
  if (index >= 0 && index >= info.total()) {
    return {grpc::StatusCode::NOT_FOUND, "episode: " + std::to_string(index) + " is not in 0.." +
                                             std::to_string(info.total() - 1)};
  }
  return LoadStoredEpisodes(jobs_, areas_, limits_, info, index, out);
}

grpc::Status Submissions::EpisodePicture(const std::string& id, int index, std::string* png) {
  std::vector<StoredEpisode> episodes;
  if (grpc::Status s = PublicEpisodes(id, index, &episodes); !s.ok()) return s;
  const StoredEpisode& e = episodes.front();
  const EpisodeRecord record = DecodeEpisode(e.episode);
  if (record.outcome == Outcome::kNoPlan || record.outcome == Outcome::kInvalid)
    return {grpc::StatusCode::NOT_FOUND, "episode: " + std::to_string(index) + " never ran"};
  *png = EncodePngRgb(EpisodePainter(*e.area).Paint(e.task, record));
  return grpc::Status::OK;
}

}  // namespace gnbench
