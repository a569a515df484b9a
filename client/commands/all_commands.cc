#include "client/commands/command.h"

namespace gnbench::client {

std::vector<std::unique_ptr<Command>> AllCommands() {
  std::vector<std::unique_ptr<Command>> all;
  for (auto make :
       {AreasCommand, AreaCommand, RenderCommand, SubmitCommand, WatchCommand, ReportCommand,
        ReplayCommand, JobsCommand, CancelCommand, RunCommand, SuitesCommand, StandingsCommand,
        SubmissionCommand, BaselinesCommand, SubmissionsCommand, WeightsCommand}) {
    all.push_back(make());
  }
  return all;
}

}  // namespace gnbench::client
