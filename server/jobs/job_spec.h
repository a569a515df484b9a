#pragma once
// A job's spec checked against the hosted areas and the server's limits, and expanded into the
// tasks it runs (areas in the spec's order, each area's tasks in their list order).
#include <grpcpp/support/status.h>

#include <string>
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/agents/registry.h"
#include "server/eval/episode.h"
#include "server/eval/task.h"
#include "server/jobs/area_registry.h"

namespace gnbench {

struct ServerLimits {
  int max_tasks_per_job = 10000;
  int max_active_jobs_per_owner = 8;  // queued or running
  int max_image_side = 1024;          // remote agents' and RenderDepth's width and height
  int max_message_bytes = 4 << 20;    // largest request the server accepts
  int max_areas_per_job = 16;
  int max_step_timeout_ms = 60000;
  // Remote runs simulate on threads of their own, outside --workers: each holds one gRPC thread
  // (the stream) and two of its own (reading actions, writing observations) from its first byte,
  // so these caps bound them from the start, before a 'start' arrives.
  int max_remote_runs = 16;             // open RemoteAgent.Run streams, starting or running
  int max_remote_runs_per_owner = 4;    // of one owner (token name, or peer address without tokens)
  int remote_start_timeout_ms = 10000;  // from the stream's opening to its 'start' message
};

struct AreaTasks {
  const Area* area = nullptr;
  std::vector<NavTask> tasks;
  std::string task_spec;  // as gnbench-eval names it in report.json: "authors", "random:N", "list"
};

struct ExpandedJob {
  std::vector<AreaTasks> areas;
  int total = 0;
  EpisodeOptions episode;
};

// The episodes' options of a spec: its step limit and protocol (a server's worker thread and a
// gnbench-worker derive them alike).
EpisodeOptions EpisodeOptionsOf(const proto::JobSpec& spec);

// Checks every field (unknown area or agent, bad counts, non-finite poses, unknown nodes, empty
// specs) and returns INVALID_ARGUMENT naming the field, or RESOURCE_EXHAUSTED over a limit.
// `agents`: the server's agents, one of which the spec must name (nullptr for remote runs, whose
// agent name is the client's label). A hidden area (--hidden-maps) is PERMISSION_DENIED unless
// `allow_hidden` (a leaderboard submission of its suite, whose areas the operator's suite file
// fixed: the limit of areas per job, a bound on requests, is then not applied).
grpc::Status ExpandJob(const proto::JobSpec& spec, const AreaRegistry& areas,
                       const ServerLimits& limits, const AgentRegistry* agents, ExpandedJob* out,
                       bool allow_hidden = false);

}  // namespace gnbench
