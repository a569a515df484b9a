#pragma once
#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

// Where Watch's events go: the call's stream (BenchmarkService) or a test's list.
class EventSink {
 public:
  virtual ~EventSink() = default;
  // False once the client is gone.
  virtual bool Write(const proto::JobEvent& event) = 0;
  virtual bool Cancelled() = 0;
};

// Streams the job's events until it ends or the client goes; a slow client only slows its own
// stream (episodes are stored and other calls answered meanwhile).
grpc::Status HandleWatch(const ServiceContext& ctx, const Caller& caller,
                         const proto::WatchRequest& request, EventSink& out);

}  // namespace gnbench
