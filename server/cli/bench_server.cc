// bench_server: what the gRPC server costs over running the same work in process, all measured in
// one invocation on this machine (loopback):
//   - a job's episodes per second through the server (submit, watch to the end) vs RunSuite in
//     process with the same number of workers;
//   - four jobs at once through the server (aggregate episodes per second);
//   - RenderDepth round trips vs rendering and encoding in process;
//   - a remote agent's steps per second (each step a depth image out and a command back) vs the
//     same episodes with an in-process agent that gives the same commands.
//
//   bench_server [--area demo] [--maps DIR] [--tasks N] [--workers K] [--steps S]
//                [--remote-episodes E] [--json]
//   bench_server --soak N [--warmup W]: the server's memory over N cycles of submit / watch /
//     cancel / remote run, and after a restart on the database they leave
#include <fcntl.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <thread>

#include "proto/gnbench.grpc.pb.h"
#include "server/area/bundle.h"
#include "server/cli/bench_support.h"
#include "server/eval/executor.h"
#include "server/expert/expert_agent.h"
#include "server/sim/depth_renderer.h"

namespace fs = std::filesystem;
using namespace gnbench;
using Clock = std::chrono::steady_clock;

namespace {

proto::JobSpec Spec(const std::string& area, int n, unsigned seed) {
  proto::JobSpec s;
  s.add_areas(area);
  s.set_agent("expert");
  s.set_seed(seed);
  s.mutable_tasks()->mutable_random()->set_count(n);
  return s;
}

// Submits and watches to the end; returns the episodes done.
int RunJob(const std::shared_ptr<grpc::Channel>& ch, const proto::JobSpec& spec) {
  auto stub = proto::Benchmark::NewStub(ch);
  grpc::ClientContext c1;
  proto::SubmitRequest q;
  *q.mutable_spec() = spec;
  proto::SubmitResponse r;
  if (const auto s = stub->Submit(&c1, q, &r); !s.ok())
    throw std::runtime_error("submit: " + s.error_message());
  grpc::ClientContext c2;
  proto::WatchRequest w;
  w.set_job(r.job().id());
  auto reader = stub->Watch(&c2, w);
  proto::JobEvent e;
  int done = 0;
  while (reader->Read(&e)) done = e.job().done();
  reader->Finish();
  return done;
}

// A remote run that turns in place: `count` episodes of `steps` steps; returns the steps done.
int RemoteRun(const std::shared_ptr<grpc::Channel>& channel, const std::string& area, int count,
              int steps, const CameraSpec& camera) {
  auto remote = proto::RemoteAgent::NewStub(channel);
  grpc::ClientContext c;
  auto stream = remote->Run(&c);
  proto::AgentMessage start;
  start.mutable_start()->mutable_spec()->add_areas(area);
  start.mutable_start()->mutable_spec()->set_agent("bench");
  start.mutable_start()->mutable_spec()->set_seed(1);
  start.mutable_start()->mutable_spec()->set_max_steps(steps);
  start.mutable_start()->mutable_spec()->mutable_tasks()->mutable_random()->set_count(count);
  start.mutable_start()->set_width(camera.width);
  start.mutable_start()->set_height(camera.height);
  stream->Write(start);
  proto::ServerMessage m;
  int done = 0;
  while (stream->Read(&m)) {
    if (m.has_observation()) {
      proto::AgentMessage a;
      a.mutable_action()->set_episode(m.observation().episode());
      a.mutable_action()->set_step(m.observation().step());
      a.mutable_action()->set_w(0.3);
      stream->Write(a);
      ++done;
    } else if (m.has_finished()) {
      stream->WritesDone();
    }
  }
  if (const grpc::Status s = stream->Finish(); !s.ok())
    throw std::runtime_error("remote run: " + s.error_message());
  return done;
}

long RssKb(pid_t pid) { return ProcStatus(pid, "VmRSS"); }

struct SoakRss {
  long fresh = 0, start = 0, peak = 0, end = 0, restarted = 0;
  double seconds = 0;
};

// The soak's cycles against `server`: the RSS at their start (after `warmup`), peak and end.
void SoakCycles(const Child& server, const std::string& area, int cycles, int warmup,
                SoakRss* rss) {
  auto channel = grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials());
  auto stub = proto::Benchmark::NewStub(channel);
  CameraSpec small;
  small.width = 32;
  small.height = 24;
  auto t = Clock::now();
  for (int i = 0; i < warmup + cycles; ++i) {
    if (i == warmup) {
      rss->start = RssKb(server.pid);
      t = Clock::now();
    }
    grpc::ClientContext c1, c2;
    proto::SubmitRequest q;
    *q.mutable_spec() = Spec(area, 10000, static_cast<unsigned>(i));
    proto::SubmitResponse r;
    if (const auto s = stub->Submit(&c1, q, &r); !s.ok())
      throw std::runtime_error("submit: " + s.error_message());
    proto::CancelRequest cq;
    cq.set_job(r.job().id());
    proto::CancelResponse cr;
    if (const auto s = stub->Cancel(&c2, cq, &cr); !s.ok())
      throw std::runtime_error("cancel: " + s.error_message());
    proto::JobSpec one = Spec(area, 1, static_cast<unsigned>(i));
    one.set_max_steps(20 + i);  // a new step limit each time: no cache may grow with them
    RunJob(channel, one);
    small.width = 32 + i % 64;  // and a new image size for each of 64 remote runs in turn
    RemoteRun(channel, area, 1, 3, small);
    if (i >= warmup) rss->peak = std::max(rss->peak, RssKb(server.pid));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the heap's trim tick
  rss->end = RssKb(server.pid);
  rss->seconds = Since(t);
}

void PrintSoak(const SoakRss& r, const std::string& area, int cycles, int warmup, bool json) {
  auto mb = [](long kb) { return kb / 1024.0; };
  if (json) {
    nlohmann::ordered_json j = {{"cycles", cycles},
                                {"warmup", warmup},
                                {"seconds", r.seconds},
                                {"rss_fresh_mb", mb(r.fresh)},
                                {"rss_start_mb", mb(r.start)},
                                {"rss_peak_mb", mb(r.peak)},
                                {"rss_end_mb", mb(r.end)},
                                {"rss_restarted_mb", mb(r.restarted)},
                                {"end_minus_start_mb", mb(r.end - r.start)}};
    std::printf("%s\n", j.dump(1).c_str());
    return;
  }
  std::printf(
      "bench_server --soak on %s: %d cycles (after %d of warm-up) of submit+cancel (10,000 "
      "tasks), submit+watch (1 episode, its own step limit), remote run (1 episode), %.0f s\n",
      area.c_str(), cycles, warmup, r.seconds);
  std::printf("%-44s %10s\n", "server RSS", "MB");
  std::printf("%-44s %10.1f\n", "fresh server (baseline)", mb(r.fresh));
  std::printf("%-44s %10.1f\n", "soak start (after warm-up)", mb(r.start));
  std::printf("%-44s %10.1f\n", "soak peak", mb(r.peak));
  std::printf("%-44s %10.1f\n", "soak end", mb(r.end));
  std::printf("%-44s %10.1f\n", "end - start", mb(r.end - r.start));
  std::printf(
      "%-44s %10.1f\n",
      ("restarted on the " + std::to_string(3 * (warmup + cycles)) + " jobs' database").c_str(),
      mb(r.restarted));
  std::printf("%-44s %10.3f\n", "restarted / fresh", static_cast<double>(r.restarted) / r.fresh);
}

// --soak N: N cycles of submit-and-cancel (a 10,000-task job), submit-and-watch (one episode, a
// step limit of its own each cycle) and a remote run (one episode of 3 steps, image widths cycling
// through 64 sizes), against a server with a database; the server's RSS at the
// start (after `warmup` cycles), its peak and the end, and a server restarted on that database
// against a fresh one.
int Soak(const fs::path& server_exe, const std::string& area, int cycles, int warmup, bool json) {
  const fs::path dir = fs::temp_directory_path() / ("bench_soak_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string db = (dir / "jobs.db").string();
  SoakRss rss;
  {
    Child clean;
    StartServer(server_exe, {"--port", "0", "--workers", "1"}, &clean, true);
    rss.fresh = RssKb(clean.pid);
  }
  {
    Child server;
    StartServer(server_exe, {"--port", "0", "--workers", "1", "--db", db}, &server, true);
    SoakCycles(server, area, cycles, warmup, &rss);
  }
  {
    Child again;
    StartServer(server_exe, {"--port", "0", "--workers", "1", "--db", db}, &again, true);
    rss.restarted = RssKb(again.pid);
  }
  fs::remove_all(dir);
  PrintSoak(rss, area, cycles, warmup, json);
  return 0;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The commands the remote client gives, for the in-process twin.
class TurnAgent final : public Agent {
 public:
  std::string name() const override { return "turn"; }
  AgentNeeds needs() const override { return {.depth = true}; }
  void Reset(const EpisodeContext&) override {}
  Action Act(const Observation&) override {
    Action a;
    a.w = 0.3;
    return a;
  }
};

// What the comparisons share: the area in process, and the server with its channel.
struct Bench {
  Bench(const Area& a, std::shared_ptr<const CompiledScene> s, std::string name)
      : area(a), scene(std::move(s)), area_name(std::move(name)) {}
  const Area& area;
  std::shared_ptr<const CompiledScene> scene;
  std::string area_name, address;
  std::shared_ptr<grpc::Channel> channel;
  int n = 0;
  SuiteOptions opt;
  std::vector<NavTask> tasks;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  void Row(const std::string& what, const std::string& unit, double baseline, double server) {
    rows.push_back({{"measure", what},
                    {"unit", unit},
                    {"in_process", baseline},
                    {"server", server},
                    {"ratio", server / baseline}});
  }
};

// 1. A job in process (before the server starts), episodes per second.
double LocalOneJob(const Bench& b) {
  const auto t = Clock::now();
  RunSuite(
      {&b.area, b.scene}, b.tasks, [] { return std::make_unique<ExpertAgent>(); }, b.opt);
  return b.n / Since(t);
}

// 1. The same job through the server.
void OneJob(Bench& b, double local_eps) {
  RunJob(b.channel, Spec(b.area_name, 1, 99));  // compiles the scene once, as a warm server has
  const auto t = Clock::now();
  const int done = RunJob(b.channel, Spec(b.area_name, b.n, 1));
  b.Row("one job (" + std::to_string(b.n) + " episodes)", "episodes/s", local_eps, done / Since(t));
}

// 2. Four jobs at once, each a quarter of the work; in process, the same four task lists in turn.
void FourJobs(Bench& b) {
  auto t = Clock::now();
  int local_four = 0;
  for (int i = 0; i < 4; ++i) {
    SuiteOptions o = b.opt;
    o.seed = 1 + i;
    local_four +=
        static_cast<int>(RunSuite(
                             {&b.area, b.scene}, RandomTasks(b.area, std::max(1, b.n / 4), 1 + i),
                             [] { return std::make_unique<ExpertAgent>(); }, o)
                             .size());
  }
  const double local_four_eps = local_four / Since(t);
  t = Clock::now();
  std::vector<std::future<int>> jobs;
  for (int i = 0; i < 4; ++i) {
    jobs.push_back(std::async(std::launch::async, [&, i] {
      return RunJob(grpc::CreateChannel(b.address, grpc::InsecureChannelCredentials()),
                    Spec(b.area_name, std::max(1, b.n / 4), 1 + i));
    }));
  }
  int total = 0;
  for (auto& j : jobs) total += j.get();
  b.Row("four jobs at once", "episodes/s", local_four_eps, total / Since(t));
}

// 3. RenderDepth round trips vs in process.
void Renders(Bench& b, int renders) {
  CameraSpec camera;
  RayCastRenderer renderer(b.scene, camera);
  const Pose2 pose = b.tasks.front().start;
  std::vector<double> local_ms, rpc_ms;
  DepthImage img;
  for (int i = 0; i < renders; ++i) {
    const auto t = Clock::now();
    renderer.Render(pose, img);
    const Grid<uint16_t> mm = DepthToMillimetres(img);
    std::string bytes(mm.data.size() * 2, '\0');
    std::memcpy(bytes.data(), mm.data.data(), bytes.size());
    local_ms.push_back(1000 * Since(t));
  }
  auto areas = proto::Areas::NewStub(b.channel);
  for (int i = 0; i < renders; ++i) {
    proto::RenderDepthRequest q;
    q.set_area(b.area_name);
    q.mutable_pose()->set_x(pose.x);
    q.mutable_pose()->set_y(pose.y);
    q.mutable_pose()->set_yaw(pose.yaw);
    proto::DepthImage r;
    grpc::ClientContext c;
    const auto t = Clock::now();
    if (const auto s = areas->RenderDepth(&c, q, &r); !s.ok())
      throw std::runtime_error(s.error_message());
    rpc_ms.push_back(1000 * Since(t));
  }
  b.Row("depth image 320x240 (median)", "ms", Median(local_ms), Median(rpc_ms));
}

// 4. A remote agent vs the same commands in process.
void RemoteAgentSteps(Bench& b, int steps, int episodes) {
  const std::vector<NavTask> few(b.tasks.begin(), b.tasks.begin() + std::min<int>(episodes, b.n));
  EpisodeOptions ro;
  ro.max_steps = steps;
  EpisodeExecutor executor;
  TurnAgent turn;
  int local_steps = 0;
  auto t = Clock::now();
  for (const NavTask& task : few)
    local_steps += executor.Run({&b.area, b.scene}, task, turn, 0, ro).steps;
  const double local_sps = local_steps / Since(t);
  t = Clock::now();
  const int remote_steps =
      RemoteRun(b.channel, b.area_name, static_cast<int>(few.size()), steps, CameraSpec{});
  b.Row("agent steps, depth 320x240", "steps/s", local_sps, remote_steps / Since(t));
}

void PrintRows(const nlohmann::ordered_json& rows, const std::string& area_name, int workers, int n,
               bool json) {
  if (json) {
    std::printf("%s\n", rows.dump(1).c_str());
    return;
  }
  std::printf("bench_server on %s: %d workers, %d tasks per job, loopback\n", area_name.c_str(),
              workers, n);
  std::printf("%-32s %-11s %12s %12s %8s\n", "measure", "unit", "in process", "server", "ratio");
  for (const auto& r : rows) {
    std::printf("%-32s %-11s %12.3f %12.3f %8.3f\n", r["measure"].get<std::string>().c_str(),
                r["unit"].get<std::string>().c_str(), r["in_process"].get<double>(),
                r["server"].get<double>(), r["ratio"].get<double>());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_server: the gRPC server's cost over in-process runs"};
  std::string area_name = "demo";
  std::vector<std::string> maps;
  int n = 48, workers = 2, renders = 200, steps = 100, remote_episodes = 4;
  bool json = false;
  app.add_option("--area", area_name, "area to run");
  app.add_option("--maps", maps, "folder of area_X.yaml bundles");
  app.add_option("--tasks", n, "random tasks per job")->check(CLI::Range(1, 10000));
  app.add_option("--workers", workers, "workers, in process and in the server")
      ->check(CLI::Range(1, 64));
  app.add_option("--renders", renders, "RenderDepth round trips")->check(CLI::Range(1, 100000));
  app.add_option("--steps", steps, "remote-agent steps per episode")->check(CLI::Range(1, 10000));
  app.add_option("--remote-episodes", remote_episodes, "remote-agent episodes (at most --tasks)")
      ->check(CLI::Range(1, 10000));
  app.add_flag("--json", json, "JSON instead of a table");
  int soak = 0, warmup = 100;
  app.add_option("--soak", soak,
                 "instead: N submit/watch/cancel/remote-run cycles, the server's RSS over them")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--warmup", warmup, "--soak: cycles before the start figure")
      ->check(CLI::Range(0, 1000000));
  CLI11_PARSE(app, argc, argv);
  const fs::path server_exe = fs::path(argv[0]).parent_path() / "gnbench-server";
  try {
    if (soak > 0) return Soak(server_exe, area_name, soak, warmup, json);
    maps.push_back(GNBENCH_DEMO_MAPS_DIR);
    const Area area = LoadArea(FindAreaYaml(maps, area_name, "--area"));
    Bench b{area, CompiledScene::Compile(area), area_name};
    b.n = n;
    b.opt.workers = workers;
    b.opt.seed = 1;
    b.tasks = RandomTasks(area, n, 1);
    const double local_eps = LocalOneJob(b);
    std::vector<std::string> args = {"--port", "0", "--workers", std::to_string(workers)};
    for (size_t i = 0; i + 1 < maps.size(); ++i) args.insert(args.end(), {"--maps", maps[i]});
    Child server;
    StartServer(server_exe, args, &server);
    b.address = server.address;
    b.channel = grpc::CreateChannel(server.address, grpc::InsecureChannelCredentials());
    OneJob(b, local_eps);
    FourJobs(b);
    Renders(b, renders);
    RemoteAgentSteps(b, steps, remote_episodes);
    PrintRows(b.rows, area_name, workers, n, json);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_server: %s\n", e.what());
    return 2;
  }
  return 0;
}
