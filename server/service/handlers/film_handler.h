#pragma once
#include <functional>

#include "proto/gnbench.grpc.pb.h"
#include "server/service/service_context.h"

namespace gnbench {

// GetFilm: the film of a stored episode (server/replay/film.h), made by the server. Anyone may
// have a public submission's; a job's needs its owner where reads are private; a hidden split's
// or a hidden area's is PERMISSION_DENIED. `write` gets the MP4 file in chunks (false: the client
// is gone).
grpc::Status HandleGetFilm(const ServiceContext& ctx, const Caller& caller,
                           const proto::FilmRequest& request,
                           const std::function<bool(const proto::FilmChunk&)>& write);

}  // namespace gnbench
