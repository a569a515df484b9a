#include "server/service/handlers/render_depth_handler.h"

#include <cmath>

#include "server/jobs/quote.h"
#include "server/sim/depth_renderer.h"
#include "server/sim/sim.h"

namespace gnbench {

grpc::Status HandleRenderDepth(const AreaRegistry& areas, int max_image_side,
                               const proto::RenderDepthRequest& request,
                               proto::DepthImage* response) {
  const Area* area = areas.Find(request.area());
  if (!area)
    return {grpc::StatusCode::INVALID_ARGUMENT, "area: unknown area " + Quote(request.area())};
  if (areas.IsHidden(request.area())) {
    return {grpc::StatusCode::PERMISSION_DENIED,
            "area: '" + request.area() + "' is a hidden area: no depth is rendered of it"};
  }
  CameraSpec camera;
  if (request.width() != 0) camera.width = request.width();
  if (request.height() != 0) camera.height = request.height();
  for (const auto& [field, value] :
       {std::pair<const char*, int>{"width", camera.width}, {"height", camera.height}}) {
    if (value > max_image_side) {
      return {grpc::StatusCode::INVALID_ARGUMENT,
              std::string(field) + ": " + std::to_string(value) +
                  " is over the server's limit of " + std::to_string(max_image_side)};
    }
  }
  if (const std::string err = camera.Validate(); !err.empty()) {
    return {
        grpc::StatusCode::INVALID_ARGUMENT,
        (camera.width < 1 || camera.width > CameraSpec::kMaxSide ? "width: " : "height: ") + err};
  }
  if (!request.has_pose()) return {grpc::StatusCode::INVALID_ARGUMENT, "pose: missing"};
  const Pose2 pose{request.pose().x(), request.pose().y(), request.pose().yaw()};
  const auto scene = areas.Scene(request.area());
  try {
    Sim sim(scene);
    sim.Reset(pose);  // the robot must fit there
    RayCastRenderer renderer(scene, camera);
    DepthImage img;
    renderer.Render(pose, img);
    response->set_width(img.width);
    response->set_height(img.height);
    response->set_depth_mm(DepthToMillimetreBytes(img));
    response->set_clip_m(camera.clip);
  } catch (const std::invalid_argument& e) {
    return {grpc::StatusCode::INVALID_ARGUMENT, e.what()};
  }
  return grpc::Status::OK;
}

}  // namespace gnbench
