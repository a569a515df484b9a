#pragma once
// The page's answers: protobuf's JSON of a message, or {"code": ..., "message": ...} with the
// HTTP status of a gRPC status code.
#include <google/protobuf/message.h>
#include <grpcpp/support/status.h>

#include <string>

namespace httplib {
struct Response;
}

namespace gnbench {

int HttpStatus(grpc::StatusCode c);
void Json(httplib::Response& res, const google::protobuf::Message& m);
void Error(httplib::Response& res, grpc::StatusCode code, const std::string& message);
// Answers with `m` when `s` is OK, else with the error.
void Reply(httplib::Response& res, const grpc::Status& s, const google::protobuf::Message& m);

}  // namespace gnbench
