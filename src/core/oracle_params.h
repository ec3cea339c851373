#pragma once
// The oracle blobfinder (Stage's blobfinder: true bearings and extents within fov and range).
// Plain data: model::World holds it as the world's `oracle` section, vision::oracle_detect
// applies it.
namespace formsim {

struct OracleParams {
  double range_max_m = 8.0;            // markers farther away are not reported
  double min_visible_fraction = 0.05;  // markers occluded beyond this are not reported
  int occlusion_samples = 24;          // rays per marker for the visible fraction
};

}  // namespace formsim
