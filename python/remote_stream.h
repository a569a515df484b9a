#pragma once
// gnbench.remote.run's transport: a RemoteAgent.Run call on gRPC C++ (Python's gRPC costs some
// 0.4 ms a step more), read ahead by a thread of its own. Python takes each server message in
// turn: an observation's depth is converted here, as the environment converts it (millimetres /
// 1000 in float32), into the caller's frame; any other message comes back serialized. While it
// waits, the GIL is released and Ctrl-C is noticed within 50 ms.
#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "proto/gnbench.grpc.pb.h"

namespace gnbench::python {

class RemoteStream {
 public:
  // Opens the call; `token` (may be empty) goes as "authorization: Bearer TOKEN".
  RemoteStream(const std::string& address, const std::string& token);
  ~RemoteStream();
  RemoteStream(const RemoteStream&) = delete;
  RemoteStream& operator=(const RemoteStream&) = delete;

  // Writes one serialized AgentMessage; false once the call is over.
  bool Write(const std::string& agent_message);
  void WritesDone();
  // The next message: false at the end of the stream. An observation fills `frame` (height x
  // width floats, which must match the message's size: std::invalid_argument otherwise) and
  // sets episode, step; any other message is serialized into `other`. `interrupted` is called,
  // with the wait's lock released, every 50 ms while nothing has come; it throws to give up.
  template <typename Interrupted>
  bool Read(float* frame, size_t frame_size, bool* observation, int* episode, int* step,
            std::string* other, Interrupted interrupted);
  void Cancel() { context_.TryCancel(); }
  // After the end: the call's status.
  grpc::Status Finish();

 private:
  enum class Took { kMessage, kEnded, kTimeout };
  void ReadAhead();
  Took Take(std::unique_ptr<proto::ServerMessage>* m);  // waits up to 50 ms
  void Convert(const proto::ServerMessage& m, float* frame, size_t frame_size, bool* observation,
               int* episode, int* step, std::string* other) const;

  grpc::ClientContext context_;
  std::unique_ptr<proto::RemoteAgent::Stub> stub_;
  std::unique_ptr<grpc::ClientReaderWriter<proto::AgentMessage, proto::ServerMessage>> stream_;
  std::thread reader_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::unique_ptr<proto::ServerMessage>> inbox_;
  bool ended_ = false;  // the stream has no more messages
  bool finished_ = false;
};

template <typename Interrupted>
bool RemoteStream::Read(float* frame, size_t frame_size, bool* observation, int* episode, int* step,
                        std::string* other, Interrupted interrupted) {
  std::unique_ptr<proto::ServerMessage> m;
  for (;;) {
    const Took took = Take(&m);
    if (took == Took::kEnded) return false;
    if (took == Took::kMessage) break;
    interrupted();
  }
  Convert(*m, frame, frame_size, observation, episode, step, other);
  return true;
}

}  // namespace gnbench::python
