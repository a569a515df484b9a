#include "server/service/remote_agent.h"

#include "server/eval/executor.h"
#include "server/jobs/episode_codec.h"
#include "server/jobs/redact.h"
#include "server/sim/depth_renderer.h"

namespace gnbench {

Action RemoteAgent::Act(const Observation& obs) {
  // One observation in flight: step N+1 goes out only once step N's has been written to the
  // stream, so a client that sends its actions ahead and never reads holds one image in the
  // server, not all of them; a reader too slow for the step deadline fails its own episode.
  if (!outbox_.Drain(std::chrono::steady_clock::now() + timeout_)) {
    throw AgentFailure(outbox_.broken() ? "client disconnected"
                                        : "agent timeout: the client did not read its observation");
  }
  proto::ServerMessage m;
  auto* o = m.mutable_observation();
  o->set_episode(episode_);
  o->set_step(obs.step);
  o->mutable_depth()->set_width(obs.depth->width);
  o->mutable_depth()->set_height(obs.depth->height);
  o->mutable_depth()->set_depth_mm(DepthToMillimetreBytes(*obs.depth));
  o->mutable_depth()->set_clip_m(clip_);
  outbox_.Send(std::move(m));
  proto::RemoteAction a;
  std::string why;
  if (!mailbox_.Wait(episode_, obs.step, std::chrono::steady_clock::now() + timeout_, &a, &why)) {
    throw AgentFailure(why);
  }
  Action out;
  out.v = a.v();
  out.w = a.w();
  return out;
}

std::string RunRemoteEpisodes(const AreaRegistry& areas, JobEngine& jobs,
                              const std::shared_ptr<Job>& job, const EpisodeOptions& options,
                              Mailbox& mailbox, Outbox& outbox, RemoteAgent& agent) {
  EpisodeExecutor executor;
  int index = 0;
  for (const AreaTasks& at : job->expanded.areas) {
    const AreaScene where{at.area, areas.Scene(at.area->name)};
    for (const NavTask& task : at.tasks) {
      std::string ended = jobs.IsCancelled(job) ? "cancelled" : "";
      if (const std::string c = mailbox.closed(); !c.empty())
        ended = c;  // a gone client comes first
      if (!ended.empty()) return ended;
      proto::ServerMessage em;
      auto* e = em.mutable_episode();
      e->set_episode(index);
      e->set_area(at.area->name);
      e->set_task_id(task.id);
      e->set_start_node(task.start_node);
      e->set_goal_node(task.goal_node);
      const ResolvedTask rt = ResolveTask(*at.area, task);
      for (size_t i = 0; i < task.plan.size(); ++i) {
        auto* ps = e->add_plan();
        ps->set_node(task.plan[i]);
        if (rt.error.empty() && i < rt.plan.behaviors.size()) {
          ps->set_behavior(static_cast<proto::Behavior>(static_cast<int>(rt.plan.behaviors[i])));
        }
      }
      e->set_max_steps(options.max_steps);
      outbox.Send(em);
      agent.SetEpisode(index);
      const EpisodeRecord rec =
          executor.Run(where, task, agent, EpisodeSeed(job->info.spec().seed(), task.id), options);
      if (rec.outcome == Outcome::kAgentFailure && rec.reason == "client disconnected")
        return rec.reason;
      if (!jobs.FinishRemoteEpisode(job, index, rec).ok()) return "storage";
      proto::ServerMessage rm;
      *rm.mutable_result() = WithoutTrace(EncodeEpisode(rec, index));
      Redact(areas, job->info, rm.mutable_result());
      outbox.Send(rm);
      ++index;
    }
  }
  return "";
}

}  // namespace gnbench
