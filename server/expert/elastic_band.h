#pragma once
// The expert's elastic band: a least-squares smoothing (Ceres) of the lattice search's path, so
// that the controller's commands change continuously along it. Three terms per band point:
// smoothness (second differences), clearance from obstacles (Ceres' bicubic interpolator over the
// area's distance transform) and a pull towards the original path. The endpoints stay fixed.
#include <Eigen/Core>
#include <vector>

#include "server/area/area.h"

namespace gnbench {

struct ElasticBandOptions {
  // The path is resampled every `spacing` metres before smoothing, so that the band can bend.
  double spacing = 0.1;  // m
  // Residual weights (each residual is weight * a length in metres, so the weights compare
  // directly): smoothness of (p[i-1] - 2 p[i] + p[i+1]); clearance, (safe_clearance - c) where
  // the clearance c is below safe_clearance; anchor, (p[i] - original p[i]).
  double smoothness_weight = 3.0;  // per metre of second difference
  double clearance_weight = 4.0;   // per metre of clearance missing
  double safe_clearance = 0.45;    // m from the nearest non-free cell
  double anchor_weight = 0.3;      // per metre moved; the expert tries 0.3 then 1.0
  int max_iterations = 30;         // Levenberg-Marquardt iterations (Ceres' default solver)
};

// The smoothed band: the resampled points after optimisation. Paths of fewer than three points
// come back as they are.
std::vector<Eigen::Vector2d> SmoothPath(const Area& area,
                                        const std::vector<Eigen::Vector2d>& points,
                                        const ElasticBandOptions& options = {});

}  // namespace gnbench
