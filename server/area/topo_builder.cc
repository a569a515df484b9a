#include "server/area/topo_builder.h"

#include <cmath>

#include "server/area/topo_builder_state.h"

namespace gnbench {
namespace topo {

TopoBuildResult Builder::Run() {
  Label();
  FindDoors();
  Skeleton();
  BuildGraph();
  for (size_t v = 0; v < vertices_.size(); ++v) vertices_[v].tip = Degree(static_cast<int>(v)) == 1;
  ConnectRegions();
  Simplify();
  AttachDoors();
  SplitCorners();
  PlaceStations();
  return Emit();
}

Kind Builder::KindAt(int r, int c) const {
  const int l = label_.at(r, c);
  return l < 0 ? Kind::kNone : kind_[l];
}

double Builder::Clearance(const Vec& p) const {
  const int r = std::clamp(static_cast<int>(std::lround(p.x())), 0, rows_ - 1);
  const int c = std::clamp(static_cast<int>(std::lround(p.y())), 0, cols_ - 1);
  return area_.clearance.at(r, c);
}

}  // namespace topo

namespace {

struct TopoOptionField {
  const char* name;
  double TopoBuildOptions::*field;
  bool angle;  // degrees, 0-180; else a length or a factor, at least 0
};

constexpr TopoOptionField kTopoOptionFields[] = {
    {"clearance", &TopoBuildOptions::clearance, false},
    {"label_reach", &TopoBuildOptions::label_reach, false},
    {"max_hole_area", &TopoBuildOptions::max_hole_area, false},
    {"spur_length", &TopoBuildOptions::spur_length, false},
    {"junction_merge", &TopoBuildOptions::junction_merge, false},
    {"door_merge", &TopoBuildOptions::door_merge, false},
    {"junction_reach", &TopoBuildOptions::junction_reach, false},
    {"corner_tolerance", &TopoBuildOptions::corner_tolerance, false},
    {"corner_tolerance_share", &TopoBuildOptions::corner_tolerance_share, false},
    {"corner_angle", &TopoBuildOptions::corner_angle, true},
    {"corner_window", &TopoBuildOptions::corner_window, false},
    {"station_offset", &TopoBuildOptions::station_offset, false},
    {"station_gap", &TopoBuildOptions::station_gap, false},
    {"station_spacing", &TopoBuildOptions::station_spacing, false},
    {"heading_reach", &TopoBuildOptions::heading_reach, false},
    {"door_depth", &TopoBuildOptions::door_depth, false},
    {"room_depth", &TopoBuildOptions::room_depth, false},
    {"straight_angle", &TopoBuildOptions::straight_angle, true},
    {"u_turn_angle", &TopoBuildOptions::u_turn_angle, true},
    {"exit_back_angle", &TopoBuildOptions::exit_back_angle, true},
};

}  // namespace

std::vector<std::string> TopoOptionNames() {
  std::vector<std::string> out;
  for (const TopoOptionField& f : kTopoOptionFields) out.push_back(f.name);
  return out;
}

void SetTopoOption(TopoBuildOptions& options, const std::string& name, const std::string& value) {
  const std::string where = name + "=" + value;
  for (const TopoOptionField& f : kTopoOptionFields) {
    if (name != f.name) continue;
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (value.empty() || used != value.size() || !std::isfinite(v))
      throw std::invalid_argument(where + ": " + name + " takes a number");
    if (f.angle && (v < 0 || v > 180))
      throw std::invalid_argument(where + ": " + name + " is an angle of 0 to 180 degrees");
    if (!f.angle && v < 0) throw std::invalid_argument(where + ": " + name + " is at least 0");
    options.*f.field = v;
    return;
  }
  std::string known;
  for (const std::string& n : TopoOptionNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument(where + ": no builder option '" + name + "' (there are " + known +
                              ")");
}

TopoBuildResult BuildTopoMap(const Area& area, const TopoBuildOptions& options) {
  return topo::Builder(area, options).Run();
}

}  // namespace gnbench
