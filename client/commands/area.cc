// gnbench area NAME: one area's counts, and its map as a PNG.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "client/commands/command.h"
#include "proto/gnbench.grpc.pb.h"

namespace gnbench::client {
namespace {

class Area : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* area = app.add_subcommand("area", "one area: counts, and its map as a PNG");
    area->add_option("NAME", name_)->required();
    area->add_option("--map", map_out_, "write the map picture here");
    area->add_option("--scale", scale_, "map pixels per cell");
    return area;
  }
  int Run(const Connection& c) override {
    auto stub = proto::Areas::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 60);
    proto::GetAreaRequest q;
    q.set_name(name_);
    q.set_include_map_png(!map_out_.empty());
    q.set_map_scale(scale_);
    proto::GetAreaResponse r;
    const grpc::Status s = stub->GetArea(&ctx, q, &r);
    if (!s.ok()) return Fail(s);
    const auto& a = r.area();
    std::printf("area %s: %d x %d cells at %.3f m (%.2f x %.2f m), %d nodes, %d edges, %d rooms\n",
                a.name().c_str(), a.cols(), a.rows(), a.resolution(), a.width_m(), a.height_m(),
                a.topo_map().nodes_size(), a.topo_map().edges_size(), a.rooms_size());
    if (!map_out_.empty()) {
      std::ofstream(map_out_, std::ios::binary) << r.map_png();
      std::printf("wrote %s\n", map_out_.c_str());
    }
    return 0;
  }

 private:
  std::string name_, map_out_;
  int scale_ = 2;
};

}  // namespace

std::unique_ptr<Command> AreaCommand() { return std::make_unique<Area>(); }

}  // namespace gnbench::client
