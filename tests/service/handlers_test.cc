// The Benchmark and Areas services' handlers, in process: each against a fake of the job engine's
// interface (server/jobs/job_engine.h) and the real demo area. What they check of the caller,
// what they pass to the engine, what they redact. The same calls over a real server and job
// engine are tested in benchmark_test, security_test and remote_agent_test.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "server/jobs/area_registry.h"
#include "server/jobs/job_engine.h"
#include "server/service/handlers/cancel_handler.h"
#include "server/service/handlers/get_area_handler.h"
#include "server/service/handlers/list_areas_handler.h"
#include "server/service/handlers/list_jobs_handler.h"
#include "server/service/handlers/render_depth_handler.h"
#include "server/service/handlers/report_handler.h"
#include "server/service/handlers/submit_handler.h"
#include "server/service/handlers/watch_handler.h"
#include "server/service/service_context.h"
#include "server/service/worker_service.h"
#include "tests/service/fake_job_engine.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

// The events a test's Watch wrote, and when the client goes.
class ListSink : public EventSink {
 public:
  std::vector<proto::JobEvent> written;
  int accept = 1 << 30;        // writes that succeed
  int cancel_after = 1 << 30;  // Cancelled() checks answered no
  bool Write(const proto::JobEvent& e) override {
    if (accept-- <= 0) return false;
    written.push_back(e);
    return true;
  }
  bool Cancelled() override { return cancel_after-- <= 0; }
};

Caller Anonymous() { return {std::nullopt, "ipv4:127.0.0.1:5555"}; }
Caller Bearer(const std::string& token) { return {"Bearer " + token, "ipv4:127.0.0.1:5555"}; }

class HandlersTest : public ::testing::Test {
 protected:
  // The demo area public, or (hidden) only as a hidden area.
  const std::string demo_dir = fs::path(testing::DemoYaml()).parent_path().string();
  const AreaRegistry public_areas{{demo_dir}};
  const AreaRegistry hidden_areas{{}, {demo_dir}};
  testing::FakeJobEngine engine;
  ServerLimits limits;
  TokenTable open;  // no tokens: everyone is anonymous
  TokenTable tokens = Tokens();
  static TokenTable Tokens() {
    TokenTable t;
    t.Add("alice", "tok-alice");
    t.Add("bob", "tok-bob");
    return t;
  }
  ServiceContext Context(const TokenTable& t, bool hidden = false, bool private_reads = false) {
    return ServiceContext{
        hidden ? hidden_areas : public_areas, engine, t, limits, private_reads, nullptr};
  }
};

TEST_F(HandlersTest, SubmitNamesItsOwnerAndQuotaKeyAndRefusesWhatIsMissing) {
  proto::SubmitRequest req;
  proto::SubmitResponse resp;
  EXPECT_EQ(HandleSubmit(Context(open), Anonymous(), req, &resp).error_message(), "spec: missing");
  EXPECT_TRUE(engine.calls.empty());
  req.mutable_spec()->add_areas("demo");
  ASSERT_TRUE(HandleSubmit(Context(open), Anonymous(), req, &resp).ok());
  EXPECT_EQ(engine.calls.back(), "Submit anonymous peer ipv4:127.0.0.1");  // quota by address
  EXPECT_EQ(resp.job().spec().areas(0), "demo");
  const grpc::Status none = HandleSubmit(Context(tokens), Anonymous(), req, &resp);
  EXPECT_EQ(none.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(HandleSubmit(Context(tokens), Bearer("tok-nobody"), req, &resp).error_message(),
            "authorization: unknown token");
  ASSERT_TRUE(HandleSubmit(Context(tokens), Bearer("tok-alice"), req, &resp).ok());
  EXPECT_EQ(engine.calls.back(), "Submit alice alice");  // quota by token name
  EXPECT_EQ(engine.calls.size(), 2u);
}

TEST_F(HandlersTest, CancelChecksTheOwnerOnlyWithTokensAndRedactsHiddenJobs) {
  engine.AddJob("job-1", "alice", "demo");
  proto::CancelRequest req;
  proto::CancelResponse resp;
  EXPECT_EQ(HandleCancel(Context(open), Anonymous(), req, &resp).error_message(), "job: empty");
  req.set_job("job-1");
  ASSERT_TRUE(HandleCancel(Context(open), Anonymous(), req, &resp).ok());
  EXPECT_EQ(engine.calls.back(), "Cancel anonymous unchecked job-1");
  EXPECT_EQ(resp.job().spec().seed(), 42u);
  ASSERT_TRUE(HandleCancel(Context(tokens), Bearer("tok-bob"), req, &resp).ok());
  EXPECT_EQ(engine.calls.back(), "Cancel bob checked job-1");  // the engine refuses a stranger
  ASSERT_TRUE(HandleCancel(Context(tokens, /*hidden=*/true), Bearer("tok-alice"), req, &resp).ok());
  EXPECT_EQ(resp.job().spec().seed(), 0u);  // a hidden area's seed never leaves the server
  req.set_job("job-9");
  EXPECT_EQ(HandleCancel(Context(open), Anonymous(), req, &resp).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(HandlersTest, ListJobsKeepsPrivateReadsToTheCallersOwn) {
  engine.AddJob("job-1", "alice", "demo");
  engine.AddJob("job-2", "bob", "demo");
  proto::ListJobsRequest req;
  proto::ListJobsResponse resp;
  ASSERT_TRUE(HandleListJobs(Context(tokens), Anonymous(), req, &resp).ok());  // open reads
  EXPECT_EQ(resp.jobs_size(), 2);
  const ServiceContext priv = Context(tokens, false, /*private_reads=*/true);
  EXPECT_EQ(HandleListJobs(priv, Anonymous(), req, &resp).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  req.set_owner("bob");
  const grpc::Status other = HandleListJobs(priv, Bearer("tok-alice"), req, &resp);
  EXPECT_EQ(other.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(other.error_message(),
            "owner: alice may list only their own jobs (reads are private here)");
  req.clear_owner();
  resp.Clear();
  ASSERT_TRUE(HandleListJobs(priv, Bearer("tok-alice"), req, &resp).ok());
  EXPECT_EQ(engine.calls.back(), "List alice");
  ASSERT_EQ(resp.jobs_size(), 1);
  EXPECT_EQ(resp.jobs(0).id(), "job-1");
  resp.Clear();
  ASSERT_TRUE(HandleListJobs(Context(open, /*hidden=*/true), Anonymous(), req, &resp).ok());
  for (const proto::JobInfo& j : resp.jobs()) EXPECT_EQ(j.spec().seed(), 0u) << j.id();
}

TEST_F(HandlersTest, ReportIsTheEnginesUnlessPrivateOrHidden) {
  engine.AddJob("job-1", "alice", "demo");
  proto::ReportRequest req;
  proto::JobReport resp;
  EXPECT_EQ(HandleReport(Context(open), Anonymous(), req, &resp).error_message(), "job: empty");
  req.set_job("job-1");
  ASSERT_TRUE(HandleReport(Context(open), Anonymous(), req, &resp).ok());
  EXPECT_EQ(resp.markdown(), "# the report of job-1");
  const ServiceContext priv = Context(tokens, false, /*private_reads=*/true);
  const grpc::Status other = HandleReport(priv, Bearer("tok-bob"), req, &resp);
  EXPECT_EQ(other.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(other.error_message(), "job: job-1 is not bob's (reads are private on this server)");
  ASSERT_TRUE(HandleReport(priv, Bearer("tok-alice"), req, &resp).ok());
  ASSERT_TRUE(HandleReport(Context(open, /*hidden=*/true), Anonymous(), req, &resp).ok());
  EXPECT_NE(resp.markdown().find("ran on a hidden area"), std::string::npos) << resp.markdown();
  EXPECT_TRUE(resp.json().empty());
  req.set_job("job-9");
  EXPECT_EQ(HandleReport(Context(open), Anonymous(), req, &resp).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(HandlersTest, WatchStreamsTheJobThenEveryEventUntilTheEnd) {
  engine.AddJob("job-1", "alice", "demo");
  for (int i = 0; i < 3; ++i) {
    proto::JobEvent e;
    *e.mutable_job() = engine.jobs[0];
    e.mutable_episode()->set_index(i);
    engine.events.push_back(e);
  }
  proto::WatchRequest req;
  req.set_job("job-1");
  ListSink sink;
  ASSERT_TRUE(HandleWatch(Context(open), Anonymous(), req, sink).ok());
  EXPECT_EQ(engine.calls.back(), "Find job-1 with episodes");
  ASSERT_EQ(sink.written.size(), 4u);  // the job as it stands, then its three episodes
  EXPECT_FALSE(sink.written[0].has_episode());
  for (int i = 0; i < 3; ++i) EXPECT_EQ(sink.written[i + 1].episode().index(), i);
  ListSink hidden;
  ASSERT_TRUE(HandleWatch(Context(open, /*hidden=*/true), Anonymous(), req, hidden).ok());
  ASSERT_EQ(hidden.written.size(), 4u);
  for (const proto::JobEvent& e : hidden.written) {
    EXPECT_FALSE(e.has_episode());
    EXPECT_EQ(e.job().spec().seed(), 0u);
  }
  // A client that goes: its stream stops (cancelled), and a refused write ends it quietly.
  engine.ended = false;
  ListSink going;
  going.cancel_after = 1;
  EXPECT_EQ(HandleWatch(Context(open), Anonymous(), req, going).error_code(),
            grpc::StatusCode::CANCELLED);
  ListSink closed;
  closed.accept = 1;
  EXPECT_TRUE(HandleWatch(Context(open), Anonymous(), req, closed).ok());
  EXPECT_EQ(closed.written.size(), 1u);
  const ServiceContext priv = Context(tokens, false, /*private_reads=*/true);
  ListSink stranger;
  EXPECT_EQ(HandleWatch(priv, Bearer("tok-bob"), req, stranger).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_TRUE(stranger.written.empty());
  req.set_job("job-9");
  EXPECT_EQ(HandleWatch(Context(open), Anonymous(), req, sink).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(HandlersTest, AreasAreListedAndHiddenOnesShowOnlyTheirTopology) {
  proto::ListAreasResponse list;
  ASSERT_TRUE(HandleListAreas(public_areas, {}, &list).ok());
  ASSERT_EQ(list.areas_size(), 1);
  EXPECT_EQ(list.areas(0).name(), "demo");
  EXPECT_GT(list.areas(0).nodes(), 0);
  proto::ListAreasResponse none;
  ASSERT_TRUE(HandleListAreas(hidden_areas, {}, &none).ok());
  EXPECT_EQ(none.areas_size(), 0);  // a hidden area is listed only as a suite's split

  proto::GetAreaRequest get;
  get.set_name("demo");
  proto::GetAreaResponse area;
  ASSERT_TRUE(HandleGetArea(public_areas, get, &area).ok());
  ASSERT_GT(area.area().topo_map().nodes_size(), 0);
  EXPECT_NE(area.area().topo_map().nodes(0).x(), 0.0);
  proto::GetAreaResponse topology;
  ASSERT_TRUE(HandleGetArea(hidden_areas, get, &topology).ok());
  EXPECT_EQ(topology.area().topo_map().nodes_size(), area.area().topo_map().nodes_size());
  EXPECT_EQ(topology.area().topo_map().nodes(0).x(), 0.0);  // no coordinate of a hidden area
  get.set_include_map_png(true);
  EXPECT_EQ(HandleGetArea(hidden_areas, get, &topology).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  ASSERT_TRUE(HandleGetArea(public_areas, get, &area).ok());
  EXPECT_EQ(area.map_png().substr(1, 3), "PNG");
  get.set_name("area_99");
  EXPECT_EQ(HandleGetArea(public_areas, get, &area).error_message(),
            "name: unknown area 'area_99'");
}

TEST_F(HandlersTest, RenderDepthGivesMillimetresAtTheAskedSizeWithinTheLimit) {
  proto::RenderDepthRequest req;
  req.set_area("demo");
  req.mutable_pose()->set_x(2.5);
  req.mutable_pose()->set_y(7.0);
  req.set_width(80);
  req.set_height(60);
  proto::DepthImage depth;
  ASSERT_TRUE(HandleRenderDepth(public_areas, 320, req, &depth).ok());
  EXPECT_EQ(depth.width(), 80);
  EXPECT_EQ(depth.height(), 60);
  EXPECT_EQ(depth.depth_mm().size(), 80u * 60u * 2u);
  req.set_width(321);
  EXPECT_EQ(HandleRenderDepth(public_areas, 320, req, &depth).error_message(),
            "width: 321 is over the server's limit of 320");
  req.set_width(80);
  EXPECT_EQ(HandleRenderDepth(hidden_areas, 320, req, &depth).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  req.clear_pose();
  EXPECT_EQ(HandleRenderDepth(public_areas, 320, req, &depth).error_message(), "pose: missing");
  req.set_area("area_99");
  EXPECT_EQ(HandleRenderDepth(public_areas, 320, req, &depth).error_message(),
            "area: unknown area 'area_99'");
}

TEST_F(HandlersTest, WorkersLeaseOnlyWithAWorkersToken) {
  proto::LeaseRequest lease;
  proto::EpisodeLease out;
  TokenTable none;
  WorkerService closed(engine, none);
  EXPECT_EQ(closed.Lease(Anonymous(), lease, &out).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  TokenTable workers;
  workers.Add("w1", "tok-w1");
  workers.Refuse(tokens, "authorization: a user's token (--tokens) cannot lease episodes");
  WorkerService service(engine, workers);
  EXPECT_EQ(service.Lease(Anonymous(), lease, &out).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(service.Lease(Bearer("tok-alice"), lease, &out).error_message(),
            "authorization: a user's token (--tokens) cannot lease episodes");
  EXPECT_TRUE(engine.calls.empty());
  lease.set_wait_s(1.5);
  const grpc::Status leased = service.Lease(Bearer("tok-w1"), lease, &out);
  ASSERT_TRUE(leased.ok()) << leased.error_message();
  ASSERT_FALSE(engine.calls.empty());
  EXPECT_EQ(engine.calls.back(), "Lease worker w1 by w1 1500 ms");
  lease.set_worker("node7/3");
  ASSERT_TRUE(service.Lease(Bearer("tok-w1"), lease, &out).ok());
  EXPECT_EQ(engine.calls.back(), "Lease node7/3 by w1 1500 ms");
  lease.set_wait_s(31);
  EXPECT_EQ(service.Lease(Bearer("tok-w1"), lease, &out).error_message(),
            "lease: wait_s: must be 0 to 30 seconds");
  lease.set_wait_s(0);
  lease.set_worker(std::string(201, 'w'));
  EXPECT_EQ(service.Lease(Bearer("tok-w1"), lease, &out).error_message(),
            "lease: worker: longer than 200 characters");
  proto::RenewRequest renew;
  renew.set_lease("L1");
  ASSERT_TRUE(service.Renew(Bearer("tok-w1"), renew).ok());
  EXPECT_EQ(engine.calls.back(), "Renew L1 by w1");
  proto::CompleteRequest done;
  done.set_lease("L1");
  done.set_error(std::string(4001, 'e'));
  EXPECT_EQ(service.Complete(Bearer("tok-w1"), done).error_message(),
            "complete: error: longer than 4000 characters");
  done.set_error("out of memory");
  ASSERT_TRUE(service.Complete(Bearer("tok-w1"), done).ok());
  EXPECT_EQ(engine.calls.back(), "Complete L1 by w1 failed: out of memory");
  EXPECT_EQ(service.Complete(Anonymous(), done).error_code(), grpc::StatusCode::UNAUTHENTICATED);
}

}  // namespace
}  // namespace gnbench
