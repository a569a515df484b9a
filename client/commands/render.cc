// gnbench render AREA --pose x,y,yaw -o depth.png: the robot's depth image (16-bit PNG, mm).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>

#include "client/commands/command.h"
#include "proto/gnbench.grpc.pb.h"
#include "server/area/depth_colour.h"
#include "server/area/image_io.h"

namespace gnbench::client {
namespace {

class Render : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* render =
        app.add_subcommand("render", "the robot's depth image at a pose (16-bit PNG, mm)");
    render->add_option("AREA", name_)->required();
    render->add_option("--pose", pose_text_, "x,y,yaw")->required();
    render->add_option("-o,--output", out_, "the depth as a 16-bit grey PNG of millimetres")
        ->required();
    render->add_option("--preview", preview_, "also an 8-bit colour picture (near warm, far cool)");
    render->add_option("--width", width_);
    render->add_option("--height", height_);
    return render;
  }
  int Run(const Connection& c) override {
    proto::RenderDepthRequest q;
    q.set_area(name_);
    char c1 = 0, c2 = 0;
    double x, y, yaw;
    std::istringstream in(pose_text_);
    if (!(in >> x >> c1 >> y >> c2 >> yaw) || c1 != ',' || c2 != ',') {
      std::fprintf(stderr, "gnbench: --pose: expected x,y,yaw, got '%s'\n", pose_text_.c_str());
      return 2;
    }
    q.mutable_pose()->set_x(x);
    q.mutable_pose()->set_y(y);
    q.mutable_pose()->set_yaw(yaw);
    q.set_width(width_);
    q.set_height(height_);
    auto stub = proto::Areas::NewStub(c.channel);
    grpc::ClientContext ctx;
    c.Prepare(ctx, 60);
    proto::DepthImage r;
    const grpc::Status s = stub->RenderDepth(&ctx, q, &r);
    if (!s.ok()) return Fail(s);
    Write(r);
    return 0;
  }

 private:
  void Write(const proto::DepthImage& r) const {
    Grid<uint16_t> mm(r.height(), r.width());
    const std::string& b = r.depth_mm();
    for (size_t i = 0; i < mm.data.size(); ++i) {
      mm.data[i] = static_cast<uint16_t>(static_cast<uint8_t>(b[2 * i]) |
                                         (static_cast<uint8_t>(b[2 * i + 1]) << 8));
    }
    WritePngGray16(out_, mm);
    std::printf("wrote %s (%dx%d)\n", out_.c_str(), r.width(), r.height());
    if (!preview_.empty()) {
      WritePngRgb(preview_, DepthPreviewOfMillimetres(mm, r.clip_m()));
      std::printf("wrote %s (colour preview, %.1f m and beyond dark blue)\n", preview_.c_str(),
                  r.clip_m());
    }
  }
  std::string name_, pose_text_, out_, preview_;
  int width_ = 320, height_ = 240;
};

}  // namespace

std::unique_ptr<Command> RenderCommand() { return std::make_unique<Render>(); }

}  // namespace gnbench::client
