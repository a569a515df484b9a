#pragma once
// The leaderboard's submissions: a suite split run as a job (built-in agent or remote agent), its
// status at every moment (queue place, ETA from the measured episode rate, running success), the
// daily limit per owner and split, and the split's standings. A submission is a job whose
// JobInfo names its suite, split and digest: it is stored, resumed and cancelled as any job.
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/jobs/area_registry.h"
#include "server/jobs/job_episodes.h"
#include "server/jobs/job_manager.h"
#include "server/leaderboard/suite.h"

namespace gnbench {

struct LeaderboardOptions {
  int daily_hidden = 5;  // submissions per owner, hidden split and rolling 24 hours (0: unlimited)
  int daily_public = 0;  // the same for public splits
  std::string secret;    // seeds hidden splits' random tasks (default: the database's own)
  // The floors of each procgen split ("SUITE/SPLIT"), written by the server (--procgen); a split
  // without them is unavailable with `procgen_unavailable` as the reason.
  std::map<std::string, std::vector<std::string>> procgen_areas;
  std::string procgen_unavailable =
      "its floors are generated only by a server started with --procgen";
  std::string weights_dir;               // where uploaded weight sets are kept, by digest
  int64_t max_weights_bytes = 32 << 20;  // an uploaded set's total size
  // Caps on stored sets (0: none): each owner's sets and their bytes (a set counts against every
  // owner who uploaded it), and the store's bytes on disk (every set once).
  int max_weight_sets_per_owner = 10;
  int64_t max_weight_bytes_per_owner = int64_t{256} << 20;
  int64_t max_weights_total_bytes = int64_t{4} << 30;
  std::function<void(const std::string&)> log;  // the operator's log (the server's stderr)
  // Owners (token names) who may name entries as the built-in baselines ("GTL", "Expert
  // (privileged)", ...: gnbench baselines); on a server without --tokens everyone may.
  std::vector<std::string> operators;
};

class Submissions {
 public:
  // Expands every split once (unavailable splits say why) and computes its digest.
  // `known_owner`: whether a name is a caller's (a token's name), for listings by owner.
  using KnownOwner = std::function<bool(const std::string&)>;
  Submissions(std::vector<Suite> suites, const AreaRegistry& areas, const AgentRegistry& agents,
              JobManager& jobs, JobStore& store, KnownOwner known_owner, const ServerLimits& limits,
              LeaderboardOptions options);

  proto::ListSuitesResponse ListSuites() const;
  grpc::Status Submit(const std::string& owner, const std::string& quota_key,
                      const proto::SubmitEntryRequest& request, proto::SubmissionStatus* out);
  // A remote agent's submission: checks the suite, split, entry and daily limit and calls
  // `create` with the split's spec and the job's tag, under the limit's lock.
  using Create = std::function<grpc::Status(const proto::JobSpec&, const proto::JobInfo& tag)>;
  // Stores a weight set from its chunks (`next` gives each in turn, false at the end), checked as
  // the first chunk's agent loads it, kept under its digest in --weights-dir.
  // RESOURCE_EXHAUSTED naming the cap when this set, not one of `owner`'s already, would take
  // them (or the store) past a cap; the refused set is not kept.
  grpc::Status UploadWeights(const std::string& owner,
                             const std::function<bool(proto::WeightChunk*)>& next,
                             proto::WeightSet* out);
  // `owner`'s sets (submission_weight_store.cc), and the deletion of one no submission of
  // theirs uses; its files go once no owner has it and no submission uses it.
  grpc::Status ListWeights(const std::string& owner, proto::ListWeightsResponse* out);
  grpc::Status DeleteWeights(const std::string& owner, const proto::DeleteWeightsRequest& request,
                             proto::DeleteWeightsResponse* out);
  grpc::Status AdmitRemote(const std::string& owner, const proto::RemoteStart& start,
                           const Create& create);
  grpc::Status Get(const std::string& id, proto::GetSubmissionResponse* out);
  grpc::Status List(const proto::ListSubmissionsRequest& request,
                    proto::ListSubmissionsResponse* out);
  grpc::Status Standings(const proto::StandingsRequest& request, proto::StandingsResponse* out);
  // Changes whenever a job ends (the standings may then change).
  uint64_t Generation() const { return jobs_.EndedCount(); }
  // The picture of a finished public submission's episode `index` (gnbench-eval's
  // pictures/episode_N.png) as PNG bytes; PERMISSION_DENIED on a hidden split.
  grpc::Status EpisodePicture(const std::string& id, int index, std::string* png);
  // A finished public submission's episodes (`index`, or all when index < 0) with their traces,
  // areas and tasks (submission_episodes.cc): PERMISSION_DENIED on a hidden split, NOT_FOUND for
  // a job that is no submission.
  grpc::Status PublicEpisodes(const std::string& id, int index, std::vector<StoredEpisode>* out);
  // Whether `job` ran on a hidden split (nothing of its episodes leaves the server).
  bool Hidden(const proto::JobInfo& job) const;
  const AreaRegistry& areas() const { return areas_; }

 private:
  struct SplitState {
    const Suite* suite = nullptr;
    const SuiteSplit* split = nullptr;
    proto::SuiteSplit info;  // as listed
    proto::JobSpec spec;     // without an agent
  };
  grpc::Status FindSplit(const std::string& suite, const std::string& split,
                         const SplitState** out) const;
  std::string FirstSplit(const std::string& suite) const;  // "" for an unknown suite
  grpc::Status CheckEntry(const proto::Entry& entry) const;
  // The split to submit to: known, available, and the entry well-formed.
  grpc::Status OpenSplit(const std::string& suite, const std::string& split,
                         const proto::Entry& entry, const SplitState** out) const;
  // What a submission's job records of its split and entry.
  static proto::JobInfo Tag(const SplitState& s, const proto::Entry& entry,
                            const std::string& method);
  // OK when `agent` loads the networks of `dir`, else INVALID_ARGUMENT naming the file and fault.
  grpc::Status CheckWeights(const std::string& agent, const std::string& dir) const;
  // At start: the staging folders (upload-PID-N) of uploads whose server process is gone (killed
  // mid-upload) are removed from --weights-dir.
  void RemoveStaleUploads() const;
  // At start: the sets in --weights-dir (stored_), and an upload recorded for each owner of a
  // submission that used a set before uploads were recorded.
  void LoadWeightStore();
  // Reads an upload's chunks into `staging`; fills `out` (files, bytes) and `agent`.
  grpc::Status ReceiveWeights(const std::function<bool(proto::WeightChunk*)>& next,
                              const std::filesystem::path& staging, std::string* agent,
                              proto::WeightSet* out) const;
  // With weights_mu_ held: OK when `owner` has `digest` already or may add a set of `bytes`,
  // else RESOURCE_EXHAUSTED naming the cap.
  grpc::Status CheckWeightCaps(const std::string& owner, const std::string& digest,
                               int64_t bytes) const;
  // PERMISSION_DENIED unless `owner` uploaded `digest`; NOT_FOUND when its files are gone.
  grpc::Status CheckWeightsOwned(const std::string& owner, const std::string& digest) const;
  // PERMISSION_DENIED when `owner` names an entry as a baseline without being an operator.
  grpc::Status CheckReserved(const std::string& owner, const proto::Entry& entry) const;
  // With limit_mu_ held: OK, or RESOURCE_EXHAUSTED saying when the next is allowed.
  grpc::Status CheckDaily(const std::string& owner, const SplitState& s) const;
  // From `jobs` (the server's, or a list holding all of `owner`'s) when given, else the store.
  std::string Quota(const std::string& owner, const SplitState& s,
                    const std::vector<proto::JobInfo>* jobs = nullptr) const;
  // Whether `job` counts against its owner's daily limit of split `s` at `now`.
  static bool Counts(const proto::JobInfo& job, const SplitState& s, int64_t now);
  // `quota`: its owner's, when the caller has counted it.
  proto::SubmissionStatus StatusOf(const proto::JobInfo& job,
                                   const std::string* quota = nullptr) const;
  grpc::Status ScoreOf(const proto::JobInfo& job, proto::Score* out);

  std::vector<Suite> suites_;
  const AreaRegistry& areas_;
  const AgentRegistry& agents_;
  JobManager& jobs_;
  JobStore& store_;
  KnownOwner known_owner_;
  const ServerLimits limits_;
  LeaderboardOptions options_;
  std::map<std::string, SplitState> splits_;  // by "suite/split"
  std::mutex limit_mu_;                       // a daily limit's check and the job's creation
  std::mutex score_mu_;
  std::mutex weights_mu_;                  // stored_, and a set's upload record with its files
  std::map<std::string, int64_t> stored_;  // the sets in --weights-dir: bytes by digest
  // The standings last built, by "suite/split", with the JobManager::EndedCount they hold for.
  std::mutex standings_mu_;
  std::map<std::string, std::pair<uint64_t, proto::StandingsResponse>> standings_;
  std::map<std::string, proto::Score> scores_;  // of finished submissions, by job id
};

}  // namespace gnbench
