// gnbench: the thin client of gnbench-server (gRPC stubs and formatting only, no simulation).
//
//   gnbench [--server HOST:PORT] [--tls-ca FILE] COMMAND ...
//     areas | area NAME [--map out.png] | render AREA --pose x,y,yaw -o depth.png [--preview c.png]
//     submit --area A [--area B] [--agent expert] [--tasks authors|random:N|FILE] [--seed S] ...
//     watch JOB | report JOB [--format md|json|csv] [-o FILE] | jobs [--owner NAME] | cancel JOB
//     run ... (submit, watch, report) [--min-success F] [--junit FILE]
//     suites | standings SUITE --split S [--format md|json|csv] | submission ID
//     submissions [--suite S] [--split P] [--owner NAME]
//     submit|run --suite S --split P --name NAME --agent A [--url U] [--description D]
// The token for calls that start or stop work comes from GNBENCH_TOKEN; --server defaults to
// GNBENCH_SERVER, else 127.0.0.1:50051. --wait S waits up to S seconds for the server to come up.
// Exit codes (client/README.md): 0 success; 1 `run` below --min-success; 2 bad input or an error
// the server reported (one line on stderr); 3 the server could not be reached; 4 the watched job
// ended without finishing (cancelled or failed).
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "client/formatting.h"
#include "client/leaderboard_format.h"
#include "proto/gnbench.grpc.pb.h"
#include "server/area/depth_colour.h"
#include "server/area/image_io.h"
#include "server/common/file_io.h"

namespace gp = gnbench::proto;

namespace {

int Fail(const grpc::Status& s) {
  std::fprintf(stderr, "gnbench: %s\n", gnbench::client::StatusLine(s).c_str());
  return s.error_code() == grpc::StatusCode::UNAVAILABLE ? 3 : 2;
}

struct Connection {
  std::shared_ptr<grpc::Channel> channel;
  std::string token;
  void Prepare(grpc::ClientContext& ctx, int seconds) const {
    if (seconds > 0)
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
    if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
  }
};

void WriteOut(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return;
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("-o: cannot write " + path);
}

struct SpecFlags {
  std::vector<std::string> areas;
  std::string agent = "expert", tasks = "authors", difficulty, protocol = "authors", random_starts;
  std::string suite, split, entry_name, url, description, weights;
  unsigned seed = 0;
  int max_steps = 0;
  gp::SubmitEntryRequest Entry(CLI::App* c) const {
    for (const char* flag : {"--area", "--tasks", "--seed", "--protocol", "--max-steps",
                             "--difficulty", "--random-starts"}) {
      if (c->count(flag) > 0)
        throw std::invalid_argument(std::string(flag) + ": the suite's split fixes it (--suite " +
                                    suite + ")");
    }
    if (split.empty()) throw std::invalid_argument("--split: needed with --suite");
    gp::SubmitEntryRequest q;
    q.set_suite(suite);
    q.set_split(split);
    q.set_agent(agent);
    q.mutable_entry()->set_name(entry_name.empty() ? agent : entry_name);
    q.mutable_entry()->set_url(url);
    q.mutable_entry()->set_description(description);
    return q;
  }
  void Add(CLI::App* c) {
    c->add_option("--area", areas, "area name (repeatable; not with --suite)");
    c->add_option("--suite", suite, "a leaderboard submission to this suite's --split");
    c->add_option("--split", split, "the suite's split (val, test)");
    c->add_option("--name", entry_name, "with --suite: the method's name in the standings");
    c->add_option("--url", url, "with --suite: a link shown with the entry");
    c->add_option("--description", description, "with --suite: a line about the method");
    c->add_option("--weights", weights,
                  "with --suite and --agent gtl, graphnav or graphnav_pf: your networks, the "
                  "cf/fd/tl/tr/s/gln[.N].gnw files of this models folder");
    c->add_option("--agent", agent, "server agent (expert)");
    c->add_option("--tasks", tasks, "authors | random:N | FILE (a gnbench task list)");
    c->add_option("--difficulty", difficulty, "with random:N, only I, II or III");
    c->add_option("--random-starts", random_starts,
                  "with random:N, node (the start room's node) or room (anywhere clear in it)");
    c->add_option("--seed", seed, "seed of random tasks and of the episodes");
    c->add_option("--protocol", protocol, "authors, neighbour, gnbench or gnbench_neighbour")
        ->check(CLI::IsMember({"authors", "neighbour", "gnbench", "gnbench_neighbour"}));
    c->add_option("--max-steps", max_steps, "step limit per episode (default: by plan length)");
  }
  gp::JobSpec Spec() const {
    if (areas.empty()) throw std::invalid_argument("--area: needed (or --suite and --split)");
    for (const std::string* f : {&split, &entry_name, &url, &description, &weights}) {
      if (!f->empty())
        throw std::invalid_argument(
            "--split, --name, --url, --description, --weights: only with --suite");
    }
    gp::JobSpec s;
    for (const auto& a : areas) s.add_areas(a);
    s.set_agent(agent);
    s.set_seed(seed);
    s.set_max_steps(max_steps);
    s.set_protocol(protocol == "neighbour"           ? gp::PROTOCOL_NEIGHBOUR
                   : protocol == "gnbench"           ? gp::PROTOCOL_GNBENCH
                   : protocol == "gnbench_neighbour" ? gp::PROTOCOL_GNBENCH_NEIGHBOUR
                                                     : gp::PROTOCOL_AUTHORS);
    if (!random_starts.empty() && tasks.rfind("random:", 0) != 0) {
      throw std::invalid_argument(
          "--random-starts: applies to --tasks random:N only, got --tasks " + tasks);
    }
    if (tasks == "authors") {
      s.mutable_tasks()->set_authors(true);
    } else if (tasks.rfind("random:", 0) == 0) {
      char* end = nullptr;
      const long n = std::strtol(tasks.c_str() + 7, &end, 10);
      if (end == tasks.c_str() + 7 || *end != '\0')
        throw std::invalid_argument("--tasks: random:N needs a count, got '" + tasks + "'");
      s.mutable_tasks()->mutable_random()->set_count(static_cast<int>(n));
      s.mutable_tasks()->mutable_random()->set_difficulty(difficulty);
      s.mutable_tasks()->mutable_random()->set_starts(random_starts);
    } else {
      *s.mutable_tasks()->mutable_list() =
          gnbench::client::ParseTaskList(gnbench::ReadFile(tasks, "--tasks"), tasks);
    }
    return s;
  }
};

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
  auto stub = gp::Leaderboard::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 600);
  gp::WeightSet set;
  auto writer = stub->UploadWeights(&ctx, &set);
  bool first = true;
  for (const fs::path& f : files) {
    const std::string bytes = gnbench::ReadFile(f.string(), "--weights");
    for (size_t at = 0; at == 0 || at < bytes.size(); at += 1 << 20) {
      gp::WeightChunk chunk;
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

int SubmitEntry(const Connection& c, gp::SubmitEntryRequest q, const std::string& weights_dir,
                std::string* id) {
  if (!weights_dir.empty()) {
    std::string digest;
    if (const int rc = UploadWeights(c, q.agent(), weights_dir, &digest)) return rc;
    q.set_weights(digest);
  }
  auto stub = gp::Leaderboard::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 600);
  gp::SubmitEntryResponse r;
  const grpc::Status s = stub->Submit(&ctx, q, &r);
  if (!s.ok()) return Fail(s);
  *id = r.submission().job().id();
  std::fprintf(stderr, "gnbench: submission %s: %s; %s\n", id->c_str(),
               r.submission().summary().c_str(), r.submission().quota().c_str());
  return 0;
}

int GetSubmission(const Connection& c, const std::string& id, gp::GetSubmissionResponse* r) {
  auto stub = gp::Leaderboard::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 120);
  gp::GetSubmissionRequest q;
  q.set_id(id);
  const grpc::Status s = stub->GetSubmission(&ctx, q, r);
  return s.ok() ? 0 : Fail(s);
}

int Submit(const Connection& c, const gp::JobSpec& spec, std::string* id) {
  auto stub = gp::Benchmark::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 120);
  gp::SubmitRequest q;
  *q.mutable_spec() = spec;
  gp::SubmitResponse r;
  const grpc::Status s = stub->Submit(&ctx, q, &r);
  if (!s.ok()) return Fail(s);
  *id = r.job().id();
  return 0;
}

// Follows a job to its end; 0 when it finished, 4 when it was cancelled or failed.
int Watch(const Connection& c, const std::string& id) {
  auto stub = gp::Benchmark::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 0);
  gp::WatchRequest q;
  q.set_job(id);
  auto reader = stub->Watch(&ctx, q);
  gnbench::client::Progress progress(isatty(fileno(stderr)) != 0);
  gp::JobEvent e;
  gp::JobInfo last;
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
  if (last.state() != gp::JOB_DONE) {
    std::fprintf(stderr, "gnbench: job %s ended %s%s%s\n", id.c_str(),
                 gnbench::client::StateName(last.state()).c_str(), last.error().empty() ? "" : ": ",
                 last.error().c_str());
    return 4;
  }
  return 0;
}

int Report(const Connection& c, const std::string& id, gp::JobReport* r) {
  auto stub = gp::Benchmark::NewStub(c.channel);
  grpc::ClientContext ctx;
  c.Prepare(ctx, 120);
  gp::ReportRequest q;
  q.set_job(id);
  const grpc::Status s = stub->GetReport(&ctx, q, r);
  return s.ok() ? 0 : Fail(s);
}

std::string Rendering(const gp::JobReport& r, const std::string& format) {
  if (format == "json") return r.json();
  if (format == "csv") return r.csv();
  return r.markdown();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench: client of the gnbench benchmark server"};
  app.require_subcommand(1);
  const char* server_env = std::getenv("GNBENCH_SERVER");
  std::string server = server_env && *server_env ? server_env : "127.0.0.1:50051";
  std::string tls_ca, name, map_out, pose_text, out, preview, job, format = "md", junit, owner;
  int scale = 2, width = 320, height = 240;
  double min_success = -1, wait_s = 0;
  app.add_option("--server", server,
                 "HOST:PORT of gnbench-server (default: $GNBENCH_SERVER, else 127.0.0.1:50051)");
  app.add_option("--wait", wait_s,
                 "wait up to this many seconds for the server to come up (default: fail at once)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--tls-ca", tls_ca, "PEM certificate(s) to trust: connect with TLS");
  auto* areas = app.add_subcommand("areas", "list the hosted areas");
  auto* area = app.add_subcommand("area", "one area: counts, and its map as a PNG");
  area->add_option("NAME", name)->required();
  area->add_option("--map", map_out, "write the map picture here");
  area->add_option("--scale", scale, "map pixels per cell");
  auto* render = app.add_subcommand("render", "the robot's depth image at a pose (16-bit PNG, mm)");
  render->add_option("AREA", name)->required();
  render->add_option("--pose", pose_text, "x,y,yaw")->required();
  render->add_option("-o,--output", out, "the depth as a 16-bit grey PNG of millimetres")
      ->required();
  render->add_option("--preview", preview, "also an 8-bit colour picture (near warm, far cool)");
  render->add_option("--width", width);
  render->add_option("--height", height);
  SpecFlags submit_flags, run_flags;
  auto* submit = app.add_subcommand("submit", "submit a job; prints its id");
  submit_flags.Add(submit);
  auto* watch = app.add_subcommand(
      "watch", "follow a job: progress bar with ETA on a terminal, lines otherwise");
  watch->add_option("JOB", job)->required();
  auto* report = app.add_subcommand("report", "a finished job's report");
  report->add_option("JOB", job)->required();
  for (CLI::App* c : {report}) {
    c->add_option("--format", format, "md, json or csv")
        ->check(CLI::IsMember({"md", "json", "csv"}));
    c->add_option("-o,--output", out, "write here instead of standard output");
  }
  auto* jobs = app.add_subcommand("jobs", "list jobs, newest first");
  jobs->add_option("--owner", owner, "only this owner's");
  auto* cancel = app.add_subcommand("cancel", "cancel a queued or running job (its owner only)");
  cancel->add_option("JOB", job)->required();
  auto* run = app.add_subcommand("run", "submit, watch and report; exit 1 below --min-success");
  run_flags.Add(run);
  run->add_option("--format", format, "md, json or csv")
      ->check(CLI::IsMember({"md", "json", "csv"}));
  run->add_option("-o,--output", out, "write the report here instead of standard output");
  run->add_option("--min-success", min_success,
                  "fail (exit 1) when the success rate is below this fraction")
      ->check(CLI::Range(0.0, 1.0));
  run->add_option("--junit", junit, "write a JUnit XML file (one test case per episode)");
  auto* suites = app.add_subcommand("suites", "the server's benchmark suites and their splits");
  std::string suite_name, split_name;
  auto* standings = app.add_subcommand("standings", "a suite split's ranked submissions");
  standings->add_option("SUITE", suite_name)->required();
  standings->add_option("--split", split_name, "the split (val, test)")->required();
  standings->add_option("--format", format, "md, json or csv")
      ->check(CLI::IsMember({"md", "json", "csv"}));
  standings->add_option("-o,--output", out, "write here instead of standard output");
  auto* submission = app.add_subcommand("submission", "where a submission stands, its figures");
  submission->add_option("ID", job)->required();
  auto* baselines = app.add_subcommand(
      "baselines", "the operator's seeding: submit the six built-in agents to a suite split");
  baselines->add_option("SUITE", suite_name)->required();
  baselines->add_option("--split", split_name, "the split (val, test)")->required();
  auto* submissions = app.add_subcommand("submissions", "leaderboard submissions, newest first");
  submissions->add_option("--suite", suite_name, "only this suite's");
  submissions->add_option("--split", split_name, "only this split's");
  submissions->add_option("--owner", owner, "only this owner's");
  bool active = false;
  submissions->add_flag("--active", active, "only the queued and running ones");
  CLI11_PARSE(app, argc, argv);

  Connection c;
  if (const char* t = std::getenv("GNBENCH_TOKEN")) c.token = t;
  try {
    std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
    if (!tls_ca.empty()) {
      grpc::SslCredentialsOptions ssl;
      ssl.pem_root_certs = gnbench::ReadFile(tls_ca, "--tls-ca");
      creds = grpc::SslCredentials(ssl);
    }
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(256 << 20);
    c.channel = grpc::CreateCustomChannel(server, creds, args);
    if (wait_s > 0 && !c.channel->WaitForConnected(
                          std::chrono::system_clock::now() +
                          std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000)))) {
      std::fprintf(stderr, "gnbench: UNAVAILABLE: no server at %s after waiting %g s\n",
                   server.c_str(), wait_s);
      return 3;
    }
    auto areas_stub = gp::Areas::NewStub(c.channel);
    if (*areas) {
      grpc::ClientContext ctx;
      c.Prepare(ctx, 60);
      gp::ListAreasResponse r;
      const grpc::Status s = areas_stub->ListAreas(&ctx, {}, &r);
      if (!s.ok()) return Fail(s);
      std::printf("%-12s %6s %6s %6s %14s\n", "area", "nodes", "edges", "rooms", "size (m)");
      for (const auto& a : r.areas()) {
        std::printf("%-12s %6d %6d %6d %6.1f x %5.1f\n", a.name().c_str(), a.nodes(), a.edges(),
                    a.rooms(), a.width_m(), a.height_m());
      }
    } else if (*area) {
      grpc::ClientContext ctx;
      c.Prepare(ctx, 60);
      gp::GetAreaRequest q;
      q.set_name(name);
      q.set_include_map_png(!map_out.empty());
      q.set_map_scale(scale);
      gp::GetAreaResponse r;
      const grpc::Status s = areas_stub->GetArea(&ctx, q, &r);
      if (!s.ok()) return Fail(s);
      const auto& a = r.area();
      std::printf(
          "area %s: %d x %d cells at %.3f m (%.2f x %.2f m), %d nodes, %d edges, %d rooms\n",
          a.name().c_str(), a.cols(), a.rows(), a.resolution(), a.width_m(), a.height_m(),
          a.topo_map().nodes_size(), a.topo_map().edges_size(), a.rooms_size());
      if (!map_out.empty()) {
        std::ofstream(map_out, std::ios::binary) << r.map_png();
        std::printf("wrote %s\n", map_out.c_str());
      }
    } else if (*render) {
      gp::RenderDepthRequest q;
      q.set_area(name);
      char c1 = 0, c2 = 0;
      double x, y, yaw;
      std::istringstream in(pose_text);
      if (!(in >> x >> c1 >> y >> c2 >> yaw) || c1 != ',' || c2 != ',') {
        std::fprintf(stderr, "gnbench: --pose: expected x,y,yaw, got '%s'\n", pose_text.c_str());
        return 2;
      }
      q.mutable_pose()->set_x(x);
      q.mutable_pose()->set_y(y);
      q.mutable_pose()->set_yaw(yaw);
      q.set_width(width);
      q.set_height(height);
      grpc::ClientContext ctx;
      c.Prepare(ctx, 60);
      gp::DepthImage r;
      const grpc::Status s = areas_stub->RenderDepth(&ctx, q, &r);
      if (!s.ok()) return Fail(s);
      gnbench::Grid<uint16_t> mm(r.height(), r.width());
      const std::string& b = r.depth_mm();
      for (size_t i = 0; i < mm.data.size(); ++i) {
        mm.data[i] = static_cast<uint16_t>(static_cast<uint8_t>(b[2 * i]) |
                                           (static_cast<uint8_t>(b[2 * i + 1]) << 8));
      }
      gnbench::WritePngGray16(out, mm);
      std::printf("wrote %s (%dx%d)\n", out.c_str(), r.width(), r.height());
      if (!preview.empty()) {
        gnbench::WritePngRgb(preview, gnbench::DepthPreviewOfMillimetres(mm, r.clip_m()));
        std::printf("wrote %s (colour preview, %.1f m and beyond dark blue)\n", preview.c_str(),
                    r.clip_m());
      }
    } else if (*submit) {
      std::string id;
      if (!submit_flags.suite.empty()) {
        if (const int rc = SubmitEntry(c, submit_flags.Entry(submit), submit_flags.weights, &id))
          return rc;
      } else if (const int rc = Submit(c, submit_flags.Spec(), &id)) {
        return rc;
      }
      std::printf("%s\n", id.c_str());
    } else if (*suites) {
      auto stub = gp::Leaderboard::NewStub(c.channel);
      grpc::ClientContext ctx;
      c.Prepare(ctx, 60);
      gp::ListSuitesResponse r;
      const grpc::Status s = stub->ListSuites(&ctx, {}, &r);
      if (!s.ok()) return Fail(s);
      std::fputs(gnbench::client::SuitesTable(r).c_str(), stdout);
    } else if (*standings) {
      auto stub = gp::Leaderboard::NewStub(c.channel);
      grpc::ClientContext ctx;
      c.Prepare(ctx, 120);
      gp::StandingsRequest q;
      q.set_suite(suite_name);
      q.set_split(split_name);
      gp::StandingsResponse r;
      const grpc::Status s = stub->Standings(&ctx, q, &r);
      if (!s.ok()) return Fail(s);
      WriteOut(out, gnbench::client::StandingsText(r, format));
    } else if (*submission) {
      gp::GetSubmissionResponse r;
      if (const int rc = GetSubmission(c, job, &r)) return rc;
      std::fputs(gnbench::client::SubmissionText(r).c_str(), stdout);
    } else if (*baselines) {
      // The server's built-in agents (server/agents/builtin.h), named as the paper's tables.
      const std::pair<const char*, const char*> kBaselines[] = {
          {"expert", "Expert (privileged)"}, {"gtl", "GTL"},           {"graphnav", "GraphNav"},
          {"graphnav_pf", "GraphNavPF"},     {"phasenet", "PhaseNet"}, {"behavrnn", "BehavRNN"}};
      for (const auto& [agent, label] : kBaselines) {
        gp::SubmitEntryRequest q;
        q.set_suite(suite_name);
        q.set_split(split_name);
        q.set_agent(agent);
        q.mutable_entry()->set_name(label);
        q.mutable_entry()->set_description(std::string("gnbench's built-in ") + agent +
                                           " with the server's models");
        std::string id;
        if (const int rc = SubmitEntry(c, q, "", &id)) return rc;
        std::printf("%s %s\n", id.c_str(), agent);
      }
    } else if (*submissions) {
      auto stub = gp::Leaderboard::NewStub(c.channel);
      grpc::ClientContext ctx;
      c.Prepare(ctx, 60);
      gp::ListSubmissionsRequest q;
      q.set_suite(suite_name);
      q.set_split(split_name);
      q.set_owner(owner);
      q.set_active(active);
      gp::ListSubmissionsResponse r;
      const grpc::Status s = stub->ListSubmissions(&ctx, q, &r);
      if (!s.ok()) return Fail(s);
      std::fputs(gnbench::client::SubmissionsTable(r).c_str(), stdout);
    } else if (*watch) {
      return Watch(c, job);
    } else if (*report) {
      gp::JobReport r;
      if (const int rc = Report(c, job, &r)) return rc;
      WriteOut(out, Rendering(r, format));
    } else if (*jobs) {
      auto stub = gp::Benchmark::NewStub(c.channel);
      grpc::ClientContext ctx;
      c.Prepare(ctx, 60);
      gp::ListJobsRequest q;
      q.set_owner(owner);
      gp::ListJobsResponse r;
      const grpc::Status s = stub->ListJobs(&ctx, q, &r);
      if (!s.ok()) return Fail(s);
      std::fputs(gnbench::client::JobsTable(r).c_str(), stdout);
    } else if (*cancel) {
      auto stub = gp::Benchmark::NewStub(c.channel);
      grpc::ClientContext ctx;
      c.Prepare(ctx, 60);
      gp::CancelRequest q;
      q.set_job(job);
      gp::CancelResponse r;
      const grpc::Status s = stub->Cancel(&ctx, q, &r);
      if (!s.ok()) return Fail(s);
      std::printf("%s cancelled (%d/%d episodes done)\n", r.job().id().c_str(), r.job().done(),
                  r.job().total());
    } else if (*run) {
      std::string id;
      const bool entry = !run_flags.suite.empty();
      if (entry) {
        if (const int rc = SubmitEntry(c, run_flags.Entry(run), run_flags.weights, &id)) return rc;
      } else if (const int rc = Submit(c, run_flags.Spec(), &id)) {
        return rc;
      }
      std::fprintf(stderr, "gnbench: job %s submitted\n", id.c_str());
      if (const int rc = Watch(c, id)) return rc;
      gp::JobReport r;
      if (entry) {
        // The submission's report: on a hidden split only its aggregate cells.
        gp::GetSubmissionResponse g;
        if (const int rc = GetSubmission(c, id, &g)) return rc;
        r = g.report();
        if (r.markdown().empty()) r.set_markdown(gnbench::client::SubmissionText(g));
      } else if (const int rc = Report(c, id, &r)) {
        return rc;
      }
      WriteOut(out, Rendering(r, format));
      if (!junit.empty()) WriteOut(junit, gnbench::client::JUnitXml(r));
      const double rate = r.success().attempts() ? static_cast<double>(r.success().successes()) /
                                                       r.success().attempts()
                                                 : 0.0;
      std::fprintf(stderr, "gnbench: %s: success %d/%d = %.1f%%\n", id.c_str(),
                   r.success().successes(), r.success().attempts(), 100.0 * rate);
      if (min_success >= 0 && rate < min_success) {
        std::fprintf(stderr, "gnbench: success rate %.1f%% is below --min-success %.1f%%\n",
                     100.0 * rate, 100.0 * min_success);
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench: %s\n", e.what());
    return 2;
  }
  return 0;
}
