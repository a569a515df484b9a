// gnbench-render: what the robot sees. Writes a 16-bit depth PNG (millimetres) and optionally an
// 8-bit colour preview. Exit codes: 0 success, 2 bad input (message on stderr).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>

#include "server/area/bundle.h"
#include "server/sim/depth_renderer.h"
#include "server/sim/sim.h"

int main(int argc, char** argv) {
  using namespace gnbench;
  CLI::App app{"gnbench-render: render the robot's depth camera at a pose"};
  std::string yaml, pose_text, out, preview, renderer = "fast";
  CameraSpec camera;
  app.add_option("AREA_YAML", yaml, "area_X.yaml")->required();
  app.add_option("--pose", pose_text, "x,y,yaw of the robot (metres, radians)")->required();
  app.add_option("-o,--output", out, "16-bit depth PNG in millimetres")->required();
  app.add_option("--preview", preview, "8-bit colour preview PNG");
  app.add_option("--renderer", renderer, "fast (ray caster) or osmesa (MuJoCo reference)")
      ->check(CLI::IsMember({"fast", "osmesa"}));
  app.add_option("--width", camera.width, "image width");
  app.add_option("--height", camera.height, "image height");
  CLI11_PARSE(app, argc, argv);
  try {
    Pose2 pose;
    char c1 = 0, c2 = 0;
    std::istringstream in(pose_text);
    if (!(in >> pose.x >> c1 >> pose.y >> c2 >> pose.yaw) || c1 != ',' || c2 != ',' || !in.eof()) {
      throw std::invalid_argument("--pose: expected x,y,yaw, got '" + pose_text + "'");
    }
    if (const std::string err = camera.Validate(); !err.empty())
      throw std::invalid_argument("--width/--height: " + err);
    const Area area = LoadArea(yaml);
    const auto scene = CompiledScene::Compile(area, {}, camera);
    Sim sim(scene);
    sim.Reset(pose);  // the robot must fit there
    std::unique_ptr<DepthRenderer> r;
    if (renderer == "fast") {
      r = std::make_unique<RayCastRenderer>(scene, camera);
    } else {
      r = std::make_unique<OsmesaRenderer>(scene, camera);
    }
    DepthImage depth;
    r->Render(pose, depth);
    WriteDepthPng16(out, depth);
    if (!preview.empty()) WritePngRgb(preview, DepthPreview(depth, camera.clip));
    std::printf("wrote %s (%dx%d, %s renderer)\n", out.c_str(), depth.width, depth.height,
                renderer.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnbench-render: %s\n", e.what());
    return 2;
  }
  return 0;
}
