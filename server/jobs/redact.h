#pragma once
// What a job on a hidden area (--hidden-maps) shows outside the server: aggregate figures only.
// Its spec loses the seed that drew its tasks (drawn from the server's secret) and any task list;
// its reports keep the Table I cells and failures by cause and lose report.md, report.json and
// episodes.csv (per-episode start poses and outcomes); its watch events lose the episode. While it
// is queued or running it shows progress (done of total) but no success count or rate: one event
// per episode (live, or replayed by Watch) with the count after each would tell every outcome. A
// remote agent on it is told of each episode's end only which episode ended after how many steps.
#include "proto/gnbench.pb.h"
#include "server/jobs/area_registry.h"
#include "server/jobs/job.h"

namespace gnbench {

inline bool OnHiddenArea(const AreaRegistry& areas, const proto::JobInfo& job) {
  for (const std::string& a : job.spec().areas()) {
    if (areas.IsHidden(a)) return true;
  }
  return false;
}

inline void Redact(const AreaRegistry& areas, proto::JobInfo* job) {
  if (!OnHiddenArea(areas, *job)) return;
  job->mutable_spec()->set_seed(0);
  if (job->spec().tasks().has_list()) job->mutable_spec()->mutable_tasks()->clear_list();
  if (JobActive(job->state())) job->clear_successes();
}

inline void Redact(const AreaRegistry& areas, proto::JobReport* report) {
  if (!OnHiddenArea(areas, report->job())) return;
  Redact(areas, report->mutable_job());
  report->set_markdown("Job " + report->job().id() +
                       " ran on a hidden area: its report holds only aggregate figures (`gnbench "
                       "submission " +
                       report->job().id() + "`).\n");
  report->clear_json();
  report->clear_csv();
  for (proto::AreaReport& a : *report->mutable_areas()) {
    a.clear_markdown();
    a.clear_json();
    a.clear_csv();
  }
}

inline void Redact(const AreaRegistry& areas, proto::JobEvent* event) {
  if (!OnHiddenArea(areas, event->job())) return;
  Redact(areas, event->mutable_job());
  event->clear_episode();
  if (JobActive(event->job().state())) event->clear_running_success_rate();
}

// The end of an episode of `job` as its remote agent is told it.
inline void Redact(const AreaRegistry& areas, const proto::JobInfo& job, proto::EpisodeResult* r) {
  if (!OnHiddenArea(areas, job)) return;
  proto::EpisodeResult kept;
  kept.set_index(r->index());
  kept.set_area(r->area());
  kept.set_task_id(r->task_id());
  kept.set_agent(r->agent());
  kept.set_plan_nodes(r->plan_nodes());
  kept.set_steps(r->steps());
  *r = kept;
}

}  // namespace gnbench
