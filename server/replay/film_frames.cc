#include "server/replay/film_frames.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "server/replay/replay_data.h"

namespace gnbench {

namespace {

constexpr double kMargin = 1.5;  // metres of map around the plan and the path
const char* const kBehaviorNames[] = {"cf", "fd", "tl", "tr", "s"};

const char* BehaviorOf(int b) { return b >= 0 && b < 5 ? kBehaviorNames[b] : "-"; }

// An ARGB32 surface holding `image` (opaque).
cairo_surface_t* SurfaceOf(const RgbImage& image) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.cols, image.rows);
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int r = 0; r < image.rows; ++r) {
    auto* row = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(r) * stride);
    for (int c = 0; c < image.cols; ++c) {
      const Rgb& p = image.at(r, c);
      row[c] = 0xff000000u | (uint32_t{p[0]} << 16) | (uint32_t{p[1]} << 8) | p[2];
    }
  }
  cairo_surface_mark_dirty(s);
  return s;
}

void Text(cairo_t* cr, double x, double y, const std::string& s) {
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

}  // namespace

FilmFrames::FilmFrames(const proto::Replay& replay, const RgbImage& map,
                       std::shared_ptr<const CompiledScene> scene, int width, int height)
    : replay_(replay), scene_(std::move(scene)), width_(width), height_(height), panel_(height) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  const auto grow = [&](double x, double y) {
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  };
  for (int n : replay.plan()) grow(replay.nodes(n).x(), replay.nodes(n).y());
  for (const proto::StepResult& s : replay.episode().trace()) grow(s.pose().x(), s.pose().y());
  const double side = std::max(x1 - x0, y1 - y0) + 2 * kMargin;
  crop_x0_ = (x0 + x1) / 2 - side / 2;
  crop_y1_ = (y0 + y1) / 2 + side / 2;
  ppm_ = panel_ / side;
  frame_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_, height_);
  path_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, panel_, panel_);
  depth_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 320, 240);
  DrawBase(map);
}

FilmFrames::~FilmFrames() {
  cairo_surface_destroy(depth_);
  cairo_surface_destroy(path_);
  cairo_surface_destroy(frame_);
}

int FilmFrames::stride() const { return cairo_image_surface_get_stride(frame_); }

void FilmFrames::DrawBase(const RgbImage& map) {
  cairo_t* cr = cairo_create(path_);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_surface_t* m = SurfaceOf(map);
  const double res = replay_.resolution(), k = res * ppm_ / replay_.scale();
  cairo_translate(
      cr, panel_x0_ + (replay_.origin_x() - 0.5 * res - crop_x0_) * ppm_,
      panel_y0_ + (crop_y1_ - replay_.origin_y() - (replay_.rows() - 0.5) * res) * ppm_);
  cairo_scale(cr, k, k);
  cairo_set_source_surface(cr, m, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
  cairo_paint(cr);
  cairo_identity_matrix(cr);
  cairo_set_source_rgba(cr, 0.2, 0.4, 0.8, 0.7);  // the plan: its nodes joined, start to goal
  cairo_set_line_width(cr, 3);
  for (int i = 0; i < replay_.plan_size(); ++i) {
    const proto::ReplayNode& n = replay_.nodes(replay_.plan(i));
    if (i == 0)
      cairo_move_to(cr, PanelX(n.x()), PanelY(n.y()));
    else
      cairo_line_to(cr, PanelX(n.x()), PanelY(n.y()));
  }
  cairo_stroke(cr);
  for (int i = 0; i < replay_.plan_size(); ++i) {
    const proto::ReplayNode& n = replay_.nodes(replay_.plan(i));
    cairo_arc(cr, PanelX(n.x()), PanelY(n.y()), 4, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  cairo_destroy(cr);
  cairo_surface_destroy(m);
}

const uint8_t* FilmFrames::Draw(int k) {
  const auto& trace = replay_.episode().trace();
  const int n = trace.size();
  k = std::clamp(k, 0, n - 1);
  cairo_t* pc = cairo_create(path_);
  cairo_set_line_width(pc, 2.5);
  cairo_set_line_cap(pc, CAIRO_LINE_CAP_ROUND);
  for (int i = std::max(1, drawn_ + 1); i <= k; ++i) {
    const double f = n > 1 ? static_cast<double>(i) / (n - 1) : 0;
    cairo_set_source_rgb(pc, 0.1 + 0.8 * f, 0.3, 0.9 - 0.8 * f);  // blue, then red: time
    cairo_move_to(pc, PanelX(trace[i - 1].pose().x()), PanelY(trace[i - 1].pose().y()));
    cairo_line_to(pc, PanelX(trace[i].pose().x()), PanelY(trace[i].pose().y()));
    cairo_stroke(pc);
  }
  drawn_ = std::max(drawn_, k);
  cairo_destroy(pc);
  cairo_t* cr = cairo_create(frame_);
  cairo_set_source_rgb(cr, 0.97, 0.97, 0.98);
  cairo_paint(cr);
  cairo_set_source_surface(cr, path_, 0, 0);
  cairo_paint(cr);
  DrawRobot(cr, trace[k]);
  DrawDepth(cr, trace[k]);
  DrawText(cr, k);
  cairo_destroy(cr);
  cairo_surface_flush(frame_);
  return cairo_image_surface_get_data(frame_);
}

void FilmFrames::DrawRobot(cairo_t* cr, const proto::StepResult& s) const {
  const double x = PanelX(s.pose().x()), y = PanelY(s.pose().y());
  const double r = std::max(4.0, 0.18 * ppm_), yaw = s.pose().yaw();
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  if (s.contact())
    cairo_set_source_rgb(cr, 0.95, 0.55, 0.1);
  else
    cairo_set_source_rgb(cr, 0.1, 0.6, 0.2);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + 2 * r * std::cos(yaw), y - 2 * r * std::sin(yaw));
  cairo_set_line_width(cr, 2.5);
  cairo_stroke(cr);
}

void FilmFrames::DrawDepth(cairo_t* cr, const proto::StepResult& s) {
  const RgbImage preview =
      DepthPreviewAt(scene_, Pose2{s.pose().x(), s.pose().y(), s.pose().yaw()});
  cairo_surface_flush(depth_);
  unsigned char* data = cairo_image_surface_get_data(depth_);
  const int stride = cairo_image_surface_get_stride(depth_);
  for (int r = 0; r < std::min(240, preview.rows); ++r) {
    auto* row = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(r) * stride);
    for (int c = 0; c < std::min(320, preview.cols); ++c) {
      const Rgb& p = preview.at(r, c);
      row[c] = 0xff000000u | (uint32_t{p[0]} << 16) | (uint32_t{p[1]} << 8) | p[2];
    }
  }
  cairo_surface_mark_dirty(depth_);
  cairo_set_source_surface(cr, depth_, panel_ + 15, 8);
  cairo_paint(cr);
}

void FilmFrames::DrawPlan(cairo_t* cr, int current, double y) const {
  const double x0 = panel_ + 15, chip = 28, right = width_ - 8;
  double x = x0;
  for (int e = 0; e < replay_.behaviors_size(); ++e) {
    if (x + chip > right) x = x0, y += 22;
    if (e < current)
      cairo_set_source_rgb(cr, 0.78, 0.85, 0.8);
    else if (e == current)
      cairo_set_source_rgb(cr, 0.2, 0.45, 0.8);
    else
      cairo_set_source_rgb(cr, 0.88, 0.89, 0.91);
    cairo_rectangle(cr, x, y - 14, chip - 3, 19);
    cairo_fill(cr);
    if (e == current)
      cairo_set_source_rgb(cr, 1, 1, 1);
    else
      cairo_set_source_rgb(cr, 0.1, 0.12, 0.15);
    Text(cr, x + 5, y, replay_.behaviors(e));
    x += chip;
  }
}

void FilmFrames::DrawText(cairo_t* cr, int k) const {
  const proto::EpisodeResult& e = replay_.episode();
  const proto::StepResult& s = e.trace(k);
  const auto name = [&](int node) {
    return node >= 0 && node < replay_.nodes_size() ? replay_.nodes(node).name() : std::string("-");
  };
  const int edges = replay_.behaviors_size();
  const int current = std::clamp(s.plan_index(), 0, std::max(0, edges - 1));
  char line[256];
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  cairo_set_source_rgb(cr, 0.1, 0.12, 0.15);
  const double x = panel_ + 15;
  double y = 268;
  std::snprintf(line, sizeof line, "%s  task %d  %s", e.area().c_str(), e.task_id(),
                e.agent().c_str());
  Text(cr, x, y, line);
  std::snprintf(line, sizeof line, "step %d / %d   t = %.1f s", s.step(), e.steps(),
                s.step() * replay_.step_seconds());
  Text(cr, x, y += 18, line);
  std::snprintf(line, sizeof line, "v = %.2f m/s   w = %.2f rad/s%s", s.v(), s.w(),
                s.contact() ? "   contact" : "");
  Text(cr, x, y += 18, line);
  std::snprintf(line, sizeof line, "behaviour: plan %s, agent %s", BehaviorOf(s.true_behavior()),
                BehaviorOf(s.agent_behavior()));
  Text(cr, x, y += 18, line);
  Text(cr, x, y += 18,
       "at " + name(s.node()) + " (plan node " + std::to_string(s.plan_index() + 1) + "/" +
           std::to_string(replay_.plan_size()) + ")");
  if (s.has_agent_node()) Text(cr, x, y += 18, "agent says: " + name(s.agent_node()));
  DrawPlan(cr, current, y += 26);
  const bool last = k + 1 == e.trace_size();
  if (e.outcome() == "success")
    cairo_set_source_rgb(cr, 0.1, 0.5, 0.2);
  else
    cairo_set_source_rgb(cr, last ? 0.75 : 0.45, 0.1, 0.1);
  std::string ending = (last ? "ended: " : "ends: ") + e.outcome();
  if (!e.reason().empty() && e.reason() != e.outcome()) ending += " (" + e.reason() + ")";
  if (ending.size() > 52) ending = ending.substr(0, 49) + "...";
  Text(cr, x, height_ - 10, ending);
}

}  // namespace gnbench
