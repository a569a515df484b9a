// gnbench replay JOB N -o film.mp4: the film of episode N of a stored job (its owner's token where
// reads are private) or of a public submission, made by the server as gnbench-eval --video does.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "client/calls.h"
#include "client/commands/command.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class ReplayEpisode : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* replay = app.add_subcommand("replay", "the film of a stored episode (H.264 MP4)");
    replay->add_option("JOB", job_, "a job or submission id")->required();
    replay->add_option("N", index_, "the episode's index in the job (0 is the first)")
        ->required()
        ->check(CLI::NonNegativeNumber);
    replay->add_option("-o,--output", out_, "the film's file")->required();
    replay->add_option("--speed", speed_, "S times faster than real time (5 frames a second)")
        ->check(CLI::Range(0.01, 1000.0));
    return replay;
  }
  int Run(const Connection& c) override {
    auto stub = proto::Benchmark::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 600);
    proto::FilmRequest q;
    q.set_job(job_);
    q.set_index(index_);
    q.set_speed(speed_);
    auto reader = stub->GetFilm(&ctx, q);
    const std::string tmp = out_ + ".part";
    std::ofstream out(tmp, std::ios::binary);
    proto::FilmChunk chunk, first;
    bool any = false;
    size_t bytes = 0;
    while (reader->Read(&chunk)) {
      if (!any) first = chunk;
      any = true;
      out.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
      bytes += chunk.data().size();
    }
    const grpc::Status s = reader->Finish();
    out.close();
    if (!s.ok() || !out) {
      std::remove(tmp.c_str());
      if (s.ok()) {
        std::fprintf(stderr, "gnbench: -o: cannot write %s\n", out_.c_str());
        return 2;
      }
      return Fail(s);
    }
    if (std::rename(tmp.c_str(), out_.c_str()) != 0) {
      std::fprintf(stderr, "gnbench: -o: cannot write %s\n", out_.c_str());
      return 2;
    }
    std::printf("wrote %s (%d frames, %dx%d, %.1f kB)\n", out_.c_str(), first.frames(),
                first.width(), first.height(), bytes / 1e3);
    return 0;
  }

 private:
  std::string job_, out_;
  int index_ = 0;
  double speed_ = 1.0;
};

}  // namespace

std::unique_ptr<Command> ReplayCommand() { return std::make_unique<ReplayEpisode>(); }

}  // namespace gnbench::client
