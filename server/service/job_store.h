#pragma once
// Persistence of jobs and their finished episodes in SQLite (--db PATH; in memory without one).
// Every write is a committed transaction before the caller reports it, so a server killed at any
// moment restarts with each stored episode exactly once.
#include <sqlite3.h>

#include <mutex>
#include <string>
#include <vector>

#include "proto/gnbench.pb.h"

namespace gnbench {

struct StoredJob {
  proto::JobInfo info;                         // spec, owner, state, error, total, remote, created
  std::vector<proto::EpisodeResult> episodes;  // by index
};

class JobStore {
 public:
  // ":memory:" for a store that lives as long as the server. Throws std::runtime_error naming
  // the file when it cannot be opened or is not a gnbench database.
  explicit JobStore(const std::string& path);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // Inserts a job and returns its id ("job-000001", from the row number).
  std::string CreateJob(const proto::JobInfo& info);
  void SetState(const std::string& id, proto::JobState state, const std::string& error);
  // Stores one finished episode; a second write of the same (job, index) is refused (returns
  // false).
  bool SaveEpisode(const std::string& id, const proto::EpisodeResult& episode);
  // Every job, oldest first; the stored episodes only of jobs still queued or running.
  std::vector<StoredJob> LoadAll();
  std::vector<proto::EpisodeResult> LoadEpisodes(const std::string& id);

 private:
  void Exec(const char* sql);
  std::vector<proto::EpisodeResult> LoadEpisodesLocked(const std::string& id);
  [[noreturn]] void Fail(const std::string& what);
  std::string path_;
  sqlite3* db_ = nullptr;
  std::mutex mutex_;
};

}  // namespace gnbench
