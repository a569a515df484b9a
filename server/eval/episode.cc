#include "server/eval/episode.h"

#include <stdexcept>

namespace gnbench {

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kDeviation:
      return "deviation";
    case Outcome::kCollision:
      return "collision";
    case Outcome::kStuck:
      return "stuck";
    case Outcome::kStepLimit:
      return "step limit";
    case Outcome::kNoConsistentPath:
      return "no plan-consistent path";
    case Outcome::kNoPlan:
      return "no plan";
    case Outcome::kInvalid:
      return "invalid task";
    case Outcome::kAgentFailure:
      return "agent failure";
  }
  return "?";
}

Outcome OutcomeFromName(const std::string& name) {
  for (Outcome o : {Outcome::kSuccess, Outcome::kDeviation, Outcome::kCollision, Outcome::kStuck,
                    Outcome::kStepLimit, Outcome::kNoConsistentPath, Outcome::kNoPlan,
                    Outcome::kInvalid, Outcome::kAgentFailure}) {
    if (name == OutcomeName(o)) return o;
  }
  throw std::invalid_argument("unknown outcome '" + name + "'");
}

const char* ProtocolName(EpisodeOptions::Protocol p) {
  return p == EpisodeOptions::Protocol::kNeighbour ? "neighbour" : "authors";
}

}  // namespace gnbench
