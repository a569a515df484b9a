#pragma once
// Episode records to and from their stored form (proto::EpisodeResult). The round trip is exact,
// so a report built from stored episodes is byte-identical to one built from the records.
#include "proto/gnbench.pb.h"
#include "server/eval/episode.h"

namespace gnbench {

proto::EpisodeResult EncodeEpisode(const EpisodeRecord& record, int index);
// Throws std::invalid_argument naming the field when the stored result is not a record.
EpisodeRecord DecodeEpisode(const proto::EpisodeResult& result);
// The result without its step trace: what watchers and remote agents receive.
proto::EpisodeResult WithoutTrace(const proto::EpisodeResult& result);

}  // namespace gnbench
