#pragma once
// The frames of a film (film.h), drawn with cairo into one BGRA buffer reused for every frame.
#include <cairo.h>

#include <memory>
#include <vector>

#include "proto/gnbench.pb.h"
#include "server/area/image_io.h"
#include "server/sim/scene.h"

namespace gnbench {

class FilmFrames {
 public:
  FilmFrames(const proto::Replay& replay, const RgbImage& map,
             std::shared_ptr<const CompiledScene> scene, int width, int height);
  ~FilmFrames();
  FilmFrames(const FilmFrames&) = delete;
  FilmFrames& operator=(const FilmFrames&) = delete;
  // Draws step `k` (in order: the path layer grows by one segment a call) and returns its pixels.
  const uint8_t* Draw(int k);
  int stride() const;

 private:
  // Map panel: metres to panel pixels.
  double PanelX(double x) const { return panel_x0_ + (x - crop_x0_) * ppm_; }
  double PanelY(double y) const { return panel_y0_ + (crop_y1_ - y) * ppm_; }
  void DrawBase(const RgbImage& map);
  void DrawRobot(cairo_t* cr, const proto::StepResult& s) const;
  void DrawDepth(cairo_t* cr, const proto::StepResult& s);
  void DrawText(cairo_t* cr, int k) const;
  void DrawPlan(cairo_t* cr, int current, double y) const;

  const proto::Replay& replay_;
  std::shared_ptr<const CompiledScene> scene_;
  int width_, height_, panel_;
  double panel_x0_ = 0, panel_y0_ = 0, crop_x0_ = 0, crop_y1_ = 0, ppm_ = 1;
  cairo_surface_t* frame_ = nullptr;  // what Draw returns
  cairo_surface_t* path_ = nullptr;   // the map panel with the path so far
  cairo_surface_t* depth_ = nullptr;  // the step's depth preview
  int drawn_ = -1;                    // the last step drawn into path_
};

}  // namespace gnbench
