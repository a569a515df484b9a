#pragma once
// The stream of one RemoteAgent.Run call as its handler uses it: the gRPC call's stream in the
// service (GrpcAgentStream), an in-process one in the handler's tests.
#include <grpcpp/grpcpp.h>

#include "proto/gnbench.grpc.pb.h"

namespace gnbench {

class AgentStream {
 public:
  virtual ~AgentStream() = default;
  // The client's next message; false once its side is closed or the call is cancelled.
  virtual bool Read(proto::AgentMessage* m) = 0;
  // False once the client is gone. One Write may run beside one pending Read.
  virtual bool Write(const proto::ServerMessage& m) = 0;
  // Ends the call: a pending Read returns false, later writes fail.
  virtual void Cancel() = 0;
};

class GrpcAgentStream : public AgentStream {
 public:
  GrpcAgentStream(grpc::ServerReaderWriter<proto::ServerMessage, proto::AgentMessage>* stream,
                  grpc::ServerContext& context)
      : stream_(stream), context_(context) {}
  bool Read(proto::AgentMessage* m) override { return stream_->Read(m); }
  bool Write(const proto::ServerMessage& m) override { return stream_->Write(m); }
  void Cancel() override { context_.TryCancel(); }

 private:
  grpc::ServerReaderWriter<proto::ServerMessage, proto::AgentMessage>* stream_;
  grpc::ServerContext& context_;
};

}  // namespace gnbench
