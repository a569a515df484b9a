#include "server/web/http_replies.h"

#include <google/protobuf/util/json_util.h>
#include <httplib.h>

#include "proto/status_name.h"

namespace gnbench {

int HttpStatus(grpc::StatusCode c) {
  switch (c) {
    case grpc::StatusCode::OK:
      return 200;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::FAILED_PRECONDITION:
      return 400;
    case grpc::StatusCode::UNAUTHENTICATED:
      return 401;
    case grpc::StatusCode::PERMISSION_DENIED:
      return 403;
    case grpc::StatusCode::NOT_FOUND:
      return 404;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return 429;
    case grpc::StatusCode::UNAVAILABLE:
      return 503;
    default:
      return 500;
  }
}

void Json(httplib::Response& res, const google::protobuf::Message& m) {
  std::string out;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  (void)google::protobuf::util::MessageToJsonString(m, &out, o);
  res.set_header("Cache-Control", "no-store");
  res.set_content(out, "application/json");
}

void Error(httplib::Response& res, grpc::StatusCode code, const std::string& message) {
  res.status = HttpStatus(code);
  std::string escaped;
  for (char c : message) {
    if (c == '"' || c == '\\') {
      escaped += '\\';
      escaped += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      escaped += ' ';
    } else {
      escaped += c;
    }
  }
  res.set_content(
      std::string("{\"code\": \"") + StatusCodeName(code) + "\", \"message\": \"" + escaped + "\"}",
      "application/json");
}

// Answers with `m` when `s` is OK, else with the error.
void Reply(httplib::Response& res, const grpc::Status& s, const google::protobuf::Message& m) {
  if (s.ok()) {
    Json(res, m);
  } else {
    Error(res, s.error_code(), s.error_message());
  }
}

}  // namespace gnbench
