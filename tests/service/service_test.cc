// gnbench-server and the gnbench client over real sockets on loopback: the Areas service, health
// checking, and bad requests.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <future>

#include "proto/gnbench.grpc.pb.h"
#include "server/area/bundle.h"
#include "server/area/image_io.h"
#include "server/sim/depth_renderer.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

class Server : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<std::string> args = {"--port", "0"};
    if (testing::HaveSharedMaps()) {
      args.push_back("--maps");
      args.push_back(testing::SharedMapsDir().string());
    }
    server_ = new testing::ChildProcess((testing::BinaryDir() / "gnbench-server").string(), args);
    const std::string line = server_->WaitForLine("listening on", 120);
    ASSERT_FALSE(line.empty()) << "the server did not start";
    address_ = line.substr(line.find("listening on ") + 13);
    address_ = address_.substr(0, address_.find(' '));
  }
  static void TearDownTestSuite() {
    server_->Kill(SIGTERM);
    EXPECT_EQ(server_->Wait(), 0) << "the server did not stop cleanly on SIGTERM";
    delete server_;
  }
  std::unique_ptr<proto::Areas::Stub> Stub() {
    return proto::Areas::NewStub(grpc::CreateChannel(address_, grpc::InsecureChannelCredentials()));
  }
  std::string Client(const std::string& args) {
    last_ = testing::RunCommand((testing::BinaryDir() / "gnbench").string() + " --server " +
                                address_ + " " + args);
    return last_.output;
  }
  static testing::ChildProcess* server_;
  static std::string address_;
  testing::CommandResult last_;
};
testing::ChildProcess* Server::server_ = nullptr;
std::string Server::address_;

TEST_F(Server, ListsItsAreas) {
  grpc::ClientContext ctx;
  proto::ListAreasResponse r;
  ASSERT_TRUE(Stub()->ListAreas(&ctx, {}, &r).ok());
  std::vector<std::string> names;
  for (const auto& a : r.areas()) names.push_back(a.name());
  EXPECT_NE(std::find(names.begin(), names.end(), "demo"), names.end());
  if (testing::HaveSharedMaps()) {
    for (const auto& a : testing::kSharedAreas)
      EXPECT_NE(std::find(names.begin(), names.end(), a), names.end()) << a;
  }
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  const std::string out = Client("areas");
  EXPECT_EQ(last_.exit_code, 0) << out;
  EXPECT_NE(out.find("demo             34     52     10"), std::string::npos) << out;
}

TEST_F(Server, GetAreaMatchesTheBundle) {
  const Area local = LoadArea(testing::DemoYaml());
  grpc::ClientContext ctx;
  proto::GetAreaRequest q;
  q.set_name("demo");
  q.set_include_map_png(true);
  proto::GetAreaResponse r;
  ASSERT_TRUE(Stub()->GetArea(&ctx, q, &r).ok());
  EXPECT_EQ(r.area().topo_map().nodes_size(), static_cast<int>(local.topo.nodes.size()));
  EXPECT_EQ(r.area().topo_map().edges_size(), static_cast<int>(local.topo.edges.size()));
  for (int i = 0; i < r.area().topo_map().nodes_size(); ++i) {
    EXPECT_EQ(r.area().topo_map().nodes(i).name(), local.topo.nodes[i].name);
    EXPECT_DOUBLE_EQ(r.area().topo_map().nodes(i).x(), local.topo.nodes[i].world.x());
  }
  ASSERT_GT(r.map_png().size(), 8u);
  EXPECT_EQ(r.map_png().substr(1, 3), "PNG");
  testing::TempDir tmp;
  const std::string map = (tmp.path() / "map.png").string();
  const std::string out = Client("area demo --map " + map);
  EXPECT_EQ(last_.exit_code, 0) << out;
  const Grid<uint8_t> img = ReadPngGray(map);
  EXPECT_EQ(img.rows, 2 * local.rows);
  EXPECT_EQ(img.cols, 2 * local.cols);
}

TEST_F(Server, RenderDepthEqualsTheLocalRenderer) {
  const Area local = LoadArea(testing::DemoYaml());
  RayCastRenderer renderer(CompiledScene::Compile(local));
  DepthImage expect;
  renderer.Render({5.0, 7.0, 0.3}, expect);
  const Grid<uint16_t> mm = DepthToMillimetres(expect);
  grpc::ClientContext ctx;
  proto::RenderDepthRequest q;
  q.set_area("demo");
  q.mutable_pose()->set_x(5.0);
  q.mutable_pose()->set_y(7.0);
  q.mutable_pose()->set_yaw(0.3);
  proto::DepthImage r;
  ASSERT_TRUE(Stub()->RenderDepth(&ctx, q, &r).ok());
  ASSERT_EQ(r.width(), 320);
  ASSERT_EQ(r.height(), 240);
  ASSERT_EQ(r.depth_mm().size(), 2u * 320 * 240);
  for (size_t i = 0; i < mm.data.size(); ++i) {
    const uint16_t v = static_cast<uint8_t>(r.depth_mm()[2 * i]) |
                       (static_cast<uint8_t>(r.depth_mm()[2 * i + 1]) << 8);
    ASSERT_EQ(v, mm.data[i]) << i;
  }
  testing::TempDir tmp;
  const std::string file = (tmp.path() / "d.png").string();
  Client("render demo --pose 5,7,0.3 -o " + file);
  ASSERT_EQ(last_.exit_code, 0) << last_.output;
  EXPECT_EQ(ReadPngGray16(file).data, mm.data);
}

TEST_F(Server, BadRequestsNameTheField) {
  auto call = [&](const proto::RenderDepthRequest& q) {
    grpc::ClientContext ctx;
    proto::DepthImage r;
    return Stub()->RenderDepth(&ctx, q, &r);
  };
  proto::RenderDepthRequest q;
  q.set_area("nowhere");
  q.mutable_pose()->set_x(5);
  q.mutable_pose()->set_y(7);
  grpc::Status s = call(q);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "area: unknown area 'nowhere'");
  q.set_area("demo");
  q.set_width(5000);
  s = call(q);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message().rfind("width: ", 0), 0u) << s.error_message();
  q.set_width(-3);
  EXPECT_EQ(call(q).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  q.set_width(0);
  q.mutable_pose()->set_x(NAN);
  s = call(q);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("pose"), std::string::npos) << s.error_message();
  q.mutable_pose()->set_x(1.0);  // in the west wall
  s = call(q);
  EXPECT_NE(s.error_message().find("collision with wall"), std::string::npos) << s.error_message();
  q.clear_pose();
  EXPECT_EQ(call(q).error_message(), "pose: missing");
  grpc::ClientContext ctx;
  proto::GetAreaRequest g;
  g.set_name("demo");
  g.set_map_scale(99);
  proto::GetAreaResponse gr;
  s = Stub()->GetArea(&ctx, g, &gr);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message().rfind("map_scale: ", 0), 0u);
  // The client prints one line and exits 2.
  const std::string out = Client("render nowhere --pose 5,7,0 -o /dev/null");
  EXPECT_EQ(last_.exit_code, 2);
  EXPECT_EQ(out, "gnbench: INVALID_ARGUMENT: area: unknown area 'nowhere'\n");
}

TEST_F(Server, AnswersHealthChecks) {
  grpc::GenericStub stub(grpc::CreateChannel(address_, grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  grpc::Slice empty("", 0);  // HealthCheckRequest{} serialises to no bytes
  grpc::ByteBuffer request(&empty, 1), response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&ctx, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                 [&](grpc::Status s) { done.set_value(s); });
  const grpc::Status s = done.get_future().get();
  ASSERT_TRUE(s.ok()) << s.error_message();
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const auto& sl : slices) bytes.append(reinterpret_cast<const char*>(sl.begin()), sl.size());
  EXPECT_EQ(bytes, std::string("\x08\x01", 2));  // status: SERVING
}

TEST(ServerProcess, UnreachableServerIsExitCode3) {
  const auto r = testing::RunCommand((testing::BinaryDir() / "gnbench").string() +
                                     " --server 127.0.0.1:1 areas");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("UNAVAILABLE"), std::string::npos) << r.output;
}

TEST(ServerProcess, BadMapsFolderIsAClearError) {
  testing::ChildProcess p((testing::BinaryDir() / "gnbench-server").string(),
                          {"--port", "0", "--maps", "/no/such/dir"});
  EXPECT_EQ(p.Wait(), 2);
}

}  // namespace
}  // namespace gnbench
