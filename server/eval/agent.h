#pragma once
// What an agent is to the judge: it declares what it consumes, is reset with the area, the plan
// and the start pose, and answers each step's observation with (v, w). The judge knows agents only
// through this header; the agents themselves live outside server/eval (server/expert, server/nav,
// server/agents, the remote agent in server/service).
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "server/area/area.h"
#include "server/area/planner.h"
#include "server/sim/depth_image.h"

namespace gnbench {

class NodeAnnotator;

struct AgentNeeds {
  bool depth = false;  // the depth image of each step
  bool pose = false;   // the ground-truth pose (privileged)
  bool node = false;   // the ground-truth node from the annotator (privileged)
  // The depth image size the agent's networks take (0: the runner's camera). Same field of view
  // and clipping; the runner renders at this size.
  int depth_width = 0, depth_height = 0;
};

struct EpisodeContext {
  const Area* area = nullptr;
  const Plan* plan = nullptr;
  Pose2 start_pose;
  int start_node = -1;
  // Privileged: set only for agents whose needs include pose or node.
  const NodeAnnotator* annotator = nullptr;
  unsigned seed = 0;                // per-episode seed for agents that draw random numbers
  bool neighbour_protocol = false;  // episodes judged with the dataset annotator's neighbour rule
  bool start_judged = false;        // the protocol judges the start pose (the authors' do)
};

struct Observation {
  int step = 0;
  const DepthImage* depth = nullptr;  // null unless needs().depth
  std::optional<Pose2> pose;          // unless needs().pose: empty
  int node = -1;                      // unless needs().node: -1
};

struct Action {
  double v = 0.0;
  double w = 0.0;
  int behavior = -1;  // the behaviour the agent selected (a Behavior), -1 when it has none
  // Agents that localise themselves: the node they believe they are at and the edge they believe
  // they are on (map indices), -1 when they have no estimate. Scored against the annotator
  // (localisation accuracy, Table II in the episodes).
  int node_estimate = -1;
  int edge_estimate = -1;
};

// Thrown by Agent::Act when the agent cannot act (a remote agent's "agent timeout" or "client
// disconnected"): the episode ends as an agent failure with what() as its reason.
class AgentFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Agent {
 public:
  virtual ~Agent() = default;
  virtual std::string name() const = 0;
  virtual AgentNeeds needs() const = 0;
  virtual void Reset(const EpisodeContext& context) = 0;
  virtual Action Act(const Observation& observation) = 0;
};

// An agent that decides at its Reset whether any path keeps the annotator on the plan (the
// expert's plan-consistent search) also implements this. The judge asks it after the Reset: the
// finding goes into the episode's record and the protocol ceiling, and an episode the agent knows
// it cannot keep ends at once as "no plan-consistent path". Other agents do not implement it.
class PlanFeasibility {
 public:
  virtual ~PlanFeasibility() = default;
  virtual std::optional<bool> consistent_path_exists() const = 0;
};

}  // namespace gnbench
