// gnbench: the thin client of gnbench-server (gRPC stubs and formatting only, no simulation).
//
//   gnbench [--server HOST:PORT] areas
//   gnbench [--server HOST:PORT] area NAME [--map out.png] [--scale N]
//   gnbench [--server HOST:PORT] render AREA --pose x,y,yaw -o depth.png [--width W --height H]
// Exit codes: 0 success, 2 bad input or an error the server reported (one line on stderr),
// 3 the server could not be reached.
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "proto/gnbench.grpc.pb.h"
#include "server/area/image_io.h"

namespace {

int Fail(const grpc::Status& s) {
  static const char* kNames[] = {"OK", "CANCELLED", "UNKNOWN", "INVALID_ARGUMENT", "DEADLINE_EXCEEDED", "NOT_FOUND",
                                 "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
                                 "ABORTED", "OUT_OF_RANGE", "UNIMPLEMENTED", "INTERNAL", "UNAVAILABLE", "DATA_LOSS",
                                 "UNAUTHENTICATED"};
  const int code = static_cast<int>(s.error_code());
  std::fprintf(stderr, "gnbench: %s: %s\n", code >= 0 && code <= 16 ? kNames[code] : "ERROR", s.error_message().c_str());
  return s.error_code() == grpc::StatusCode::UNAVAILABLE ? 3 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnbench: client of the gnbench benchmark server"};
  app.require_subcommand(1);
  std::string server = "127.0.0.1:50051", name, map_out, pose_text, out;
  int scale = 2, width = 320, height = 240;
  app.add_option("--server", server, "HOST:PORT of gnbench-server");
  auto* areas = app.add_subcommand("areas", "list the hosted areas");
  auto* area = app.add_subcommand("area", "one area: counts, and its map as a PNG");
  area->add_option("NAME", name)->required();
  area->add_option("--map", map_out, "write the map picture here");
  area->add_option("--scale", scale, "map pixels per cell");
  auto* render = app.add_subcommand("render", "the robot's depth image at a pose (16-bit PNG, mm)");
  render->add_option("AREA", name)->required();
  render->add_option("--pose", pose_text, "x,y,yaw")->required();
  render->add_option("-o,--output", out)->required();
  render->add_option("--width", width);
  render->add_option("--height", height);
  CLI11_PARSE(app, argc, argv);

  auto channel = grpc::CreateChannel(server, grpc::InsecureChannelCredentials());
  auto stub = gnbench::proto::Areas::NewStub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  try {
    if (*areas) {
      gnbench::proto::ListAreasResponse r;
      const grpc::Status s = stub->ListAreas(&ctx, {}, &r);
      if (!s.ok()) return Fail(s);
      std::printf("%-12s %6s %6s %6s %14s\n", "area", "nodes", "edges", "rooms", "size (m)");
      for (const auto& a : r.areas()) {
        std::printf("%-12s %6d %6d %6d %6.1f x %5.1f\n", a.name().c_str(), a.nodes(), a.edges(), a.rooms(), a.width_m(),
                    a.height_m());
      }
    } else if (*area) {
      gnbench::proto::GetAreaRequest q;
      q.set_name(name);
      q.set_include_map_png(!map_out.empty());
      q.set_map_scale(scale);
      gnbench::proto::GetAreaResponse r;
      const grpc::Status s = stub->GetArea(&ctx, q, &r);
      if (!s.ok()) return Fail(s);
      const auto& a = r.area();
      std::printf("area %s: %d x %d cells at %.3f m (%.2f x %.2f m), %d nodes, %d edges, %d rooms\n", a.name().c_str(),
                  a.cols(), a.rows(), a.resolution(), a.width_m(), a.height_m(), a.topo_map().nodes_size(),
                  a.topo_map().edges_size(), a.rooms_size());
      if (!map_out.empty()) {
        std::ofstream(map_out, std::ios::binary) << r.map_png();
        std::printf("wrote %s\n", map_out.c_str());
      }
    } else if (*render) {
      gnbench::proto::RenderDepthRequest q;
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
      gnbench::proto::DepthImage r;
      const grpc::Status s = stub->RenderDepth(&ctx, q, &r);
      if (!s.ok()) return Fail(s);
      gnbench::Grid<uint16_t> mm(r.height(), r.width());
      const std::string& b = r.depth_mm();
      for (size_t i = 0; i < mm.data.size(); ++i) {
        mm.data[i] = static_cast<uint16_t>(static_cast<uint8_t>(b[2 * i]) | (static_cast<uint8_t>(b[2 * i + 1]) << 8));
      }
      gnbench::WritePngGray16(out, mm);
      std::printf("wrote %s (%dx%d)\n", out.c_str(), r.width(), r.height());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench: %s\n", e.what());
    return 2;
  }
  return 0;
}
