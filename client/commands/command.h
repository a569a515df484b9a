#pragma once
// A subcommand of gnbench: it adds itself and its flags to the app, and runs over a connection
// (its exit code: client/README.md). One file per subcommand in client/commands/.
#include <memory>
#include <vector>

#include "client/connection.h"

namespace CLI {
class App;
}

namespace gnbench::client {

class Command {
 public:
  virtual ~Command() = default;
  // Adds the subcommand to `app`; returns it (parsed: the one to run).
  virtual CLI::App* Add(CLI::App& app) = 0;
  virtual int Run(const Connection& c) = 0;
};

// Every subcommand, in the order `gnbench --help` lists them.
std::vector<std::unique_ptr<Command>> AllCommands();

std::unique_ptr<Command> AreasCommand();
std::unique_ptr<Command> AreaCommand();
std::unique_ptr<Command> RenderCommand();
std::unique_ptr<Command> SubmitCommand();
std::unique_ptr<Command> WatchCommand();
std::unique_ptr<Command> ReportCommand();
std::unique_ptr<Command> ReplayCommand();
std::unique_ptr<Command> JobsCommand();
std::unique_ptr<Command> CancelCommand();
std::unique_ptr<Command> RunCommand();
std::unique_ptr<Command> SuitesCommand();
std::unique_ptr<Command> StandingsCommand();
std::unique_ptr<Command> SubmissionCommand();
std::unique_ptr<Command> BaselinesCommand();
std::unique_ptr<Command> SubmissionsCommand();
std::unique_ptr<Command> WeightsCommand();

}  // namespace gnbench::client
