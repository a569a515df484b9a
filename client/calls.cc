#include "client/calls.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "client/formatting.h"
#include "proto/gnbench.grpc.pb.h"
#include "server/common/file_io.h"

namespace gnbench::client {

// Sends the network files of `dir` (cf/fd/tl/tr/s/gln[.N].gnw) in chunks of 1 MB; the server
// checks them as `agent` loads them and answers with the set's digest.
int UploadWeights(const Connection& c, const std::string& agent, const std::string& dir,
                  std::string* digest) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::invalid_argument("--weights: " + dir + " is not a folder");
  static const std::regex kName(R"((cf|fd|tl|tr|s|gln)(\.[0-9]+)?\.gnw)");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (std::regex_match(e.path().filename().string(), kName)) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::invalid_argument("--weights: no cf.gnw, fd.gnw, ... in " + dir);
  auto stub = proto::Leaderboard::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 600);
  proto::WeightSet set;
  auto writer = stub->UploadWeights(&ctx, &set);
  bool first = true;
  for (const fs::path& f : files) {
    const std::string bytes = ReadFile(f.string(), "--weights");
    for (size_t at = 0; at == 0 || at < bytes.size(); at += 1 << 20) {
      proto::WeightChunk chunk;
      if (first) chunk.set_agent(agent);
      first = false;
      chunk.set_name(f.filename().string());
      chunk.set_data(bytes.substr(at, 1 << 20));
      if (!writer->Write(chunk)) break;  // the server has answered: Finish says why
    }
  }
  writer->WritesDone();
  const grpc::Status s = writer->Finish();
  if (!s.ok()) return Fail(s);
  *digest = set.digest();
  std::fprintf(stderr, "gnbench: weights %s: %d files, %lld bytes\n", digest->c_str(),
               set.files_size(), static_cast<long long>(set.bytes()));
  return 0;
}

int SubmitEntry(const Connection& c, proto::SubmitEntryRequest q, const std::string& weights_dir,
                std::string* id) {
  if (!weights_dir.empty()) {
    std::string digest;
    if (const int rc = UploadWeights(c, q.agent(), weights_dir, &digest)) return rc;
    q.set_weights(digest);
  }
  auto stub = proto::Leaderboard::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 600);
  proto::SubmitEntryResponse r;
  const grpc::Status s = stub->Submit(&ctx, q, &r);
  if (!s.ok()) return Fail(s);
  *id = r.submission().job().id();
  std::fprintf(stderr, "gnbench: submission %s: %s; %s\n", id->c_str(),
               r.submission().summary().c_str(), r.submission().quota().c_str());
  return 0;
}

int GetSubmission(const Connection& c, const std::string& id, proto::GetSubmissionResponse* r) {
  auto stub = proto::Leaderboard::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 120);
  proto::GetSubmissionRequest q;
  q.set_id(id);
  const grpc::Status s = stub->GetSubmission(&ctx, q, r);
  return s.ok() ? 0 : Fail(s);
}

int Submit(const Connection& c, const proto::JobSpec& spec, std::string* id) {
  auto stub = proto::Benchmark::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 120);
  proto::SubmitRequest q;
  *q.mutable_spec() = spec;
  proto::SubmitResponse r;
  const grpc::Status s = stub->Submit(&ctx, q, &r);
  if (!s.ok()) return Fail(s);
  *id = r.job().id();
  return 0;
}

// Follows a job to its end; 0 when it finished, 4 when it was cancelled or failed.
int Watch(const Connection& c, const std::string& id) {
  auto stub = proto::Benchmark::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 0);
  proto::WatchRequest q;
  q.set_job(id);
  auto reader = stub->Watch(&ctx, q);
  Progress progress(isatty(fileno(stderr)) != 0);
  proto::JobEvent e;
  proto::JobInfo last;
  while (reader->Read(&e)) {
    last = e.job();
    if (e.has_episode()) {
      progress.Episode(e);
    } else {
      progress.Status(e);
    }
  }
  const grpc::Status s = reader->Finish();
  if (!s.ok()) return Fail(s);
  progress.End(last);
  if (last.state() != proto::JOB_DONE) {
    std::fprintf(stderr, "gnbench: job %s ended %s%s%s\n", id.c_str(),
                 StateName(last.state()).c_str(), last.error().empty() ? "" : ": ",
                 last.error().c_str());
    return 4;
  }
  return 0;
}

int Report(const Connection& c, const std::string& id, proto::JobReport* r) {
  auto stub = proto::Benchmark::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 120);
  proto::ReportRequest q;
  q.set_job(id);
  const grpc::Status s = stub->GetReport(&ctx, q, r);
  return s.ok() ? 0 : Fail(s);
}

std::string Rendering(const proto::JobReport& r, const std::string& format) {
  if (format == "json") return r.json();
  if (format == "csv") return r.csv();
  return r.markdown();
}

int SubmitFlags(const Connection& c, const SpecFlags& flags, CLI::App* cmd, std::string* id) {
  if (flags.is_entry()) return SubmitEntry(c, flags.Entry(cmd), flags.weights, id);
  return Submit(c, flags.Spec(), id);
}

}  // namespace gnbench::client
