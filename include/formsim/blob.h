#pragma once
// A colour blob found in a camera image (Player's blobfinder vocabulary). Pixel coordinates:
// x right, y down, origin at the image's top-left corner, pixel centres at +0.5.
namespace formsim {

struct Blob {
  int color_id = 0;    // the robot id whose marker hue matched
  double cx_px = 0.0;  // centroid
  double cy_px = 0.0;
  double area_px = 0.0;  // pixel count
  int left_px = 0;       // bounding box, inclusive-exclusive: [left, right) x [top, bottom)
  int top_px = 0;
  int right_px = 0;
  int bottom_px = 0;
};

}  // namespace formsim
