#include "python/remote_stream.h"

#include <chrono>
#include <stdexcept>

namespace gnbench::python {

RemoteStream::RemoteStream(const std::string& address, const std::string& token) {
  auto channel = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  stub_ = proto::RemoteAgent::NewStub(channel);
  if (!token.empty()) context_.AddMetadata("authorization", "Bearer " + token);
  stream_ = stub_->Run(&context_);
  reader_ = std::thread([this] { ReadAhead(); });
}

RemoteStream::~RemoteStream() {
  if (finished_) return;
  context_.TryCancel();  // a call not finished: cancelled, its status not wanted
  Finish();
}

void RemoteStream::ReadAhead() {
  for (;;) {
    auto m = std::make_unique<proto::ServerMessage>();
    const bool ok = stream_->Read(m.get());
    std::lock_guard<std::mutex> lock(mu_);
    if (!ok) {
      ended_ = true;
      cv_.notify_all();
      return;
    }
    inbox_.push_back(std::move(m));
    cv_.notify_all();
  }
}

RemoteStream::Took RemoteStream::Take(std::unique_ptr<proto::ServerMessage>* m) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return !inbox_.empty() || ended_; });
  if (!inbox_.empty()) {
    *m = std::move(inbox_.front());
    inbox_.pop_front();
    return Took::kMessage;
  }
  return ended_ ? Took::kEnded : Took::kTimeout;
}

void RemoteStream::Convert(const proto::ServerMessage& m, float* frame, size_t frame_size,
                           bool* observation, int* episode, int* step, std::string* other) const {
  *observation = m.has_observation();
  if (!*observation) {
    m.SerializeToString(other);
    return;
  }
  const proto::RemoteObservation& o = m.observation();
  const std::string& mm = o.depth().depth_mm();
  const size_t n = static_cast<size_t>(o.depth().width()) * o.depth().height();
  if (n != frame_size || mm.size() != 2 * n) {
    throw std::invalid_argument("observation " + std::to_string(o.step()) + ": depth of " +
                                std::to_string(o.depth().width()) + "x" +
                                std::to_string(o.depth().height()) + " (" +
                                std::to_string(mm.size()) + " bytes), not the frame asked for");
  }
  const auto* bytes = reinterpret_cast<const unsigned char*>(mm.data());
  for (size_t i = 0; i < n; ++i) {  // little-endian uint16 millimetres, as the server sends
    const uint16_t v = static_cast<uint16_t>(bytes[2 * i] | (bytes[2 * i + 1] << 8));
    frame[i] = v / 1000.0f;
  }
  *episode = o.episode();
  *step = o.step();
}

bool RemoteStream::Write(const std::string& agent_message) {
  proto::AgentMessage m;
  if (!m.ParseFromString(agent_message)) throw std::invalid_argument("not an AgentMessage");
  return stream_->Write(m);
}

void RemoteStream::WritesDone() { stream_->WritesDone(); }

grpc::Status RemoteStream::Finish() {
  if (reader_.joinable()) reader_.join();
  finished_ = true;
  return stream_->Finish();
}

}  // namespace gnbench::python
