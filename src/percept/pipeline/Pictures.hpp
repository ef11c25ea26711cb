#pragma once
/// The pictures a run leaves (`percept demo` / `percept run`): snapshot tiles of the cameras
/// with the fused skeletons drawn in, and the trajectories seen from above. OpenCV stays in
/// the .cpp file.

#include "percept/core/Camera.hpp"
#include "percept/core/Frame.hpp"
#include "percept/core/Image.hpp"
#include "percept/core/Track.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace percept::pipeline {

/// What a person can look at: color, else IR contrast-stretched, else depth in false color;
/// empty without any image.
ColorImage Viewable(const Frame& frame);

/// A 400 px wide tile: `image` (as Viewable gives it; empty: a grey placeholder) with the
/// tracks' skeletons projected into it through the camera's pose at that frame (into the
/// color imager when the image is the color's, else the depth's), and `label` written on top.
/// A track identified by face re-identification gets its name (or "P" and its stable id) in
/// yellow over its head.
ColorImage SnapshotTile(ColorImage image, const CameraInfo* camera, const Isometry3d& T_world_cam,
                        const std::vector<Track>& tracks, const std::string& label);

/// Tiles in rows (each row's tiles side by side, shorter ones padded black), rows stacked.
ColorImage Mosaic(const std::vector<std::vector<ColorImage>>& rows);

using Paths = std::map<std::int64_t, std::vector<Eigen::Vector2d>>;
/// The trajectories from above: the fixed cameras (with their viewing direction), each track's
/// path in its person colour with its id, the true paths in grey, on a metric grid.
ColorImage TopView(const NetworkInfo& network, const Paths& tracks, const Paths& truth);

}  // namespace percept::pipeline
