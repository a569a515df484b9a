#pragma once
// The calls more than one command makes: submitting a job or a leaderboard entry (with its
// weights), watching a job to its end, and fetching reports. Each returns the command's exit code
// (0 when it succeeded) and prints what went wrong.
#include <string>

#include "client/connection.h"
#include "client/spec_flags.h"
#include "proto/gnbench.pb.h"

namespace gnbench::client {

// Sends the network files of `dir` (cf/fd/tl/tr/s/gln[.N].gnw) in chunks of 1 MB; the server
// checks them as `agent` loads them and answers with the set's digest.
int UploadWeights(const Connection& c, const std::string& agent, const std::string& dir,
                  std::string* digest);
// A leaderboard entry, its weights uploaded first when `weights_dir` is given.
int SubmitEntry(const Connection& c, proto::SubmitEntryRequest q, const std::string& weights_dir,
                std::string* id);
int GetSubmission(const Connection& c, const std::string& id, proto::GetSubmissionResponse* r);
int Submit(const Connection& c, const proto::JobSpec& spec, std::string* id);
// The job or, with --suite, the entry that `flags` (of subcommand `cmd`) describe.
int SubmitFlags(const Connection& c, const SpecFlags& flags, CLI::App* cmd, std::string* id);
// Follows a job to its end; 0 when it finished, 4 when it was cancelled or failed.
int Watch(const Connection& c, const std::string& id);
int Report(const Connection& c, const std::string& id, proto::JobReport* r);
// The report as md, json or csv.
std::string Rendering(const proto::JobReport& r, const std::string& format);

}  // namespace gnbench::client
