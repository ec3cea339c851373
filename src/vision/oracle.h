#pragma once
// Ground truth of a colour marker in a camera, and the Stage-style geometric oracle blobfinder
// built on it. Pure maths: the world's occlusion comes in as a callback (the caller casts its
// physics rays), so this needs no Bullet, GL or model.
//
// Method. A marker is a vertical cylinder. Its silhouette is sampled in view-angle space: the
// horizontal view angle phi between the two tangent lines (columns), and for each column the
// elevation between the lowest and highest ray that meets the cylinder's cross-section in that
// column's vertical plane (rows), so the visible end cap (camera above the top or below the
// bottom) is part of the silhouette. Each grid cell is projected (pinhole, then lens distortion)
// as the quad of its four corner rays and clipped exactly against the image rectangle; one
// blocked() ray from the camera centre to the surface point seen through the cell's centre
// decides whether the cell is occluded.
// - visible_fraction is the solid-angle share of the silhouette that is unoccluded and inside
//   the image (lens-independent; for small markers equal to the pixel-area share).
// - Pixel quantities (centroid, area, box) are weighted by each cell's projected pixel area.
// Cells with a corner behind the camera (or, with distortion, far outside the field of view
// where Brown-Conrady folds over) are not projected and count as not visible.
#include <functional>
#include <vector>

#include "core/blob.h"
#include "core/camera_effects.h"
#include "core/math.h"
#include "core/oracle_params.h"
#include "core/pinhole.h"

namespace formsim::vision {

// A robot's colour marker in the world: a vertical cylinder centred at center_W.
struct MarkerCylinder {
  int id = 0;
  Vec3 center_W = Vec3::Zero();
  double radius_m = 0.0;
  double height_m = 0.0;
};

struct OracleCamera {
  Isometry3 X_W_C = Isometry3::Identity();  // C as in core/pinhole.h: x forward, y left, z up
  Intrinsics k;
  int width_px = 0;
  int height_px = 0;
  LensDistortion distortion;
};

// True when something other than the observer and the target blocks the segment (the caller
// ignores those two robots). An empty function blocks nothing.
using SegmentBlocked = std::function<bool(const Vec3& from_W, const Vec3& to_W)>;

struct MarkerTruth {
  int id = 0;
  double range_m = 0.0;  // camera centre to marker axis, horizontal (in W)
  // Bearing of the marker centre in C's xy plane (CCW+, 0 = optical axis).
  double bearing_rad = 0.0;
  bool in_front = false;  // the marker centre is in front of the camera (x_C > 0)
  // Pixel-area centroid of the unoccluded silhouette, not clipped to the image (so it may lie
  // outside); when all of it is occluded, of the whole silhouette; the principal point when no
  // part of the silhouette is in front of the camera.
  Vec2 centroid_px = Vec2::Zero();
  double visible_fraction = 0.0;  // share of the silhouette inside the image and unoccluded
  // Sub-pixel width and height of the whole projected silhouette (unclipped, unoccluded).
  Vec2 size_px = Vec2::Zero();
  // The oracle's blob: centroid of the visible part, area = visible projected area in px, box
  // the visible part's bounding box in whole pixels (pixel-centre rule) clipped to the image.
  // Empty box and zero area when nothing is visible.
  Blob box;
};

// samples: grid cells over the silhouette, i.e. blocked() rays (at most); at least 1.
MarkerTruth marker_truth(const OracleCamera& cam, const MarkerCylinder& m,
                         const SegmentBlocked& blocked, int samples);

// The oracle's settings are the world's `oracle` section (core/oracle_params.h).
using formsim::OracleParams;

// Stage-style blobfinder: appends a blob for each requested id whose marker is in front, within
// range_max_m and at least min_visible_fraction visible (and some of it visible at all), in
// request order (like BlobDetector::detect's targets), at most one per id; ids without a marker
// are skipped. truths, when given, gets appended the truth of each requested id that has a
// marker, in request order, whether or not it gave a blob.
void oracle_detect(const OracleCamera& cam, const std::vector<MarkerCylinder>& markers,
                   const std::vector<int>& wanted_ids, const SegmentBlocked& blocked,
                   const OracleParams& p, std::vector<Blob>& out,
                   std::vector<MarkerTruth>* truths = nullptr);

}  // namespace formsim::vision
