#pragma once
// What a job on a hidden area (--hidden-maps) shows outside the server: aggregate figures only.
// Its spec loses the seed that drew its tasks (drawn from the server's secret) and any task list;
// its reports keep the Table I cells and failures by cause and lose report.md, report.json and
// episodes.csv (per-episode start poses and outcomes); its watch events lose the episode.
#include "proto/gnbench.pb.h"
#include "server/jobs/area_registry.h"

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
}

}  // namespace gnbench
