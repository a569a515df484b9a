#include "server/mapcheck/map_problem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "server/area/draw.h"

namespace gnbench {
namespace {

std::string Names(const Area& area, const std::vector<int>& nodes) {
  std::string s;
  for (int n : nodes) s += (s.empty() ? "" : " ") + area.topo.nodes[n].name;
  return s;
}

Plan PlanOf(const Area& area, const std::vector<int>& nodes) {
  Plan p;
  p.nodes = nodes;
  for (size_t i = 0; i + 1 < nodes.size(); ++i) {
    const int e = area.topo.FindEdge(nodes[i], nodes[i + 1]);
    p.edges.push_back(e);
    p.behaviors.push_back(e >= 0 ? area.topo.edges[e].behavior : Behavior::kCorridorFollow);
  }
  return p;
}

// The picture's part that shows the problem: around the last plan node reached, the next one,
// the blockers and the start (edge, route), or the whole plan (transit, no plan), 3 m padded.
struct Box {
  int x0, y0, x1, y1;
};
Box FocusBox(const Area& area, const MapProblem& p, int scale) {
  std::vector<Eigen::Vector2d> pts;
  const TopoMap& t = area.topo;
  if (p.kind == ProblemKind::kEdge || p.kind == ProblemKind::kRoute) {
    pts.push_back({p.start.x, p.start.y});
    size_t last = 0;
    for (size_t i = 0; i < p.plan.size(); ++i) {
      if (std::find(p.reached.begin(), p.reached.end(), p.plan[i]) != p.reached.end()) last = i;
    }
    pts.push_back(t.nodes[p.plan[last]].world);
    pts.push_back(t.nodes[p.plan[std::min(last + 1, p.plan.size() - 1)]].world);
    for (size_t i = 0; i < p.blockers.size() && i < 3; ++i) {
      pts.push_back(t.nodes[p.blockers[i].first].world);
    }
  } else {
    for (int n : p.plan) pts.push_back(t.nodes[n].world);
    pts.push_back(t.nodes[p.start_node].world);
    pts.push_back(t.nodes[p.goal_node].world);
  }
  const double pad = 3.0 / area.resolution() * scale;
  Box b{1 << 30, 1 << 30, -(1 << 30), -(1 << 30)};
  for (const auto& w : pts) {
    const Eigen::Vector2d q = WorldToImage(area, w, scale);
    b.x0 = std::min(b.x0, static_cast<int>(q.x() - pad));
    b.y0 = std::min(b.y0, static_cast<int>(q.y() - pad));
    b.x1 = std::max(b.x1, static_cast<int>(q.x() + pad));
    b.y1 = std::max(b.y1, static_cast<int>(q.y() + pad));
  }
  return b;
}

RgbImage Crop(const RgbImage& img, Box b) {
  b.x0 = std::max(b.x0, 0);
  b.y0 = std::max(b.y0, 0);
  b.x1 = std::min(b.x1, img.cols - 1);
  b.y1 = std::min(b.y1, img.rows - 1);
  if (b.x1 < b.x0 || b.y1 < b.y0) return img;
  RgbImage out(b.y1 - b.y0 + 1, b.x1 - b.x0 + 1, Rgb{255, 255, 255});
  for (int r = 0; r < out.rows; ++r) {
    for (int c = 0; c < out.cols; ++c) out.at(r, c) = img.at(b.y0 + r, b.x0 + c);
  }
  return out;
}

}  // namespace

std::string DescribeProblem(const Area& area, const MapProblem& p) {
  const TopoMap& t = area.topo;
  std::ostringstream out;
  out << ProblemKindName(p.kind) << ": ";
  if (p.kind == ProblemKind::kEdge) {
    const Edge& e = t.edges[p.edge];
    out << t.nodes[e.source].name << " -" << BehaviorName(e.behavior) << "-> "
        << t.nodes[e.target].name << " cannot be driven on its own";
  } else {
    out << t.nodes[p.start_node].name << " -> " << t.nodes[p.goal_node].name;
  }
  if (p.kind == ProblemKind::kNoPlan) out << ": no plan in the graph";
  if (p.kind == ProblemKind::kTransit) {
    out << ": the plan passes through";
    for (const auto& r : p.through) out << " " << r;
  }
  if (p.kind == ProblemKind::kRoute) {
    char pose[96];
    std::snprintf(pose, sizeof pose, " from (%.2f, %.2f)", p.start.x, p.start.y);
    out << pose << ": no plan-consistent path";
  }
  if (p.kind == ProblemKind::kEdge || p.kind == ProblemKind::kRoute) {
    if (p.plain_path) out << " with the expert's margins (one without them)";
  }
  if (p.kind == ProblemKind::kEdge || p.kind == ProblemKind::kRoute) {
    out << "; reached [" << Names(area, p.reached) << "]; blocked by";
    if (p.blockers.empty()) out << " nothing (walls or the start)";
    for (size_t i = 0; i < p.blockers.size() && i < 3; ++i) {
      out << " " << t.nodes[p.blockers[i].first].name << " (" << p.blockers[i].second << ")";
    }
  }
  return out.str();
}

nlohmann::json ProblemJson(const Area& area, const MapProblem& p) {
  const TopoMap& t = area.topo;
  auto names = [&](const std::vector<int>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (int n : v) a.push_back(t.nodes[n].name);
    return a;
  };
  nlohmann::json j = {{"kind", ProblemKindName(p.kind)},
                      {"start", t.nodes[p.start_node].name},
                      {"goal", t.nodes[p.goal_node].name},
                      {"plan", names(p.plan)},
                      {"text", DescribeProblem(area, p)}};
  if (p.edge >= 0) j["edge"] = t.edges[p.edge].tag;
  if (p.kind == ProblemKind::kEdge || p.kind == ProblemKind::kRoute) {
    j["start_pose"] = {p.start.x, p.start.y, p.start.yaw};
    j["reached"] = names(p.reached);
    j["plain_path"] = p.plain_path;
    nlohmann::json b = nlohmann::json::array();
    for (const auto& [n, count] : p.blockers)
      b.push_back({{"node", t.nodes[n].name}, {"count", count}});
    j["blockers"] = b;
  }
  if (p.kind == ProblemKind::kTransit) j["through"] = p.through;
  return j;
}

nlohmann::json CheckReportJson(const Area& area, const MapCheckReport& r) {
  nlohmann::json counts = nlohmann::json::object();
  for (ProblemKind k :
       {ProblemKind::kEdge, ProblemKind::kRoute, ProblemKind::kNoPlan, ProblemKind::kTransit}) {
    counts[ProblemKindName(k)] = r.Count(k);
  }
  nlohmann::json problems = nlohmann::json::array();
  for (const MapProblem& p : r.problems) problems.push_back(ProblemJson(area, p));
  return {{"ok", r.ok()},
          {"edges_checked", r.edges_checked},
          {"pairs_checked", r.pairs_checked},
          {"starts", r.starts},
          {"counts", counts},
          {"problems", problems}};
}

RgbImage DrawProblem(const Area& area, const MapProblem& p, int scale) {
  const Plan plan = PlanOf(area, p.plan);
  DrawOptions o;
  o.scale = scale;
  o.plan = p.plan.size() >= 2 ? &plan : nullptr;
  RgbImage img = DrawArea(area, o);
  const double r = 3.0 * scale;
  for (int n : p.plan) {
    const bool reached = std::find(p.reached.begin(), p.reached.end(), n) != p.reached.end();
    const Eigen::Vector2d q = WorldToImage(area, area.topo.nodes[n].world, scale);
    DrawDisc(img, q.x(), q.y(), r, reached ? Rgb{0, 170, 0} : Rgb{150, 150, 150});
  }
  for (const auto& [n, count] : p.blockers) {
    const Eigen::Vector2d q = WorldToImage(area, area.topo.nodes[n].world, scale);
    DrawDisc(img, q.x(), q.y(), r * 1.3, Rgb{220, 0, 0});
  }
  if (p.kind == ProblemKind::kEdge || p.kind == ProblemKind::kRoute) {
    const Eigen::Vector2d a = WorldToImage(area, {p.start.x, p.start.y}, scale);
    const Eigen::Vector2d b = WorldToImage(
        area, {p.start.x + 0.6 * std::cos(p.start.yaw), p.start.y + 0.6 * std::sin(p.start.yaw)},
        scale);
    DrawArrow(img, a.x(), a.y(), b.x(), b.y(), Rgb{0, 0, 0}, scale, 4.0 * scale);
  }
  return Crop(img, FocusBox(area, p, scale));
}

}  // namespace gnbench
