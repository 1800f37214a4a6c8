// Recorded observations for perception without a simulator (`sfa infer --observations DIR`, the paper's
// real-world mode with four RealSense cameras): DIR holds one fused point cloud per step, PLY or PCD, taken in
// file-name order (step_000.ply = P_0 before any action, step_001.ply after the first action, ...). Each cloud
// is in the normalised world frame of SPEC §2 (Z up, the object's rest-state box scaled into [-1, 1]^3; fuse and
// normalise before, e.g. with the calibration of the cameras), with fields x y z, colour (rgb / rgba packed or
// red green blue as uchar, 0..255) and optionally normal_x normal_y normal_z (otherwise estimated).
#pragma once
#include <filesystem>
#include <vector>

#include "infer/frame.h"

namespace sfa::infer {

// The cloud files of DIR in order. Throws std::runtime_error naming DIR when it is missing or holds fewer than 2.
std::vector<std::filesystem::path> list_recorded_clouds(const std::filesystem::path& dir);

// Reads one PLY/PCD file with PCL's io. Throws std::runtime_error "<file>: ..." on an unreadable file, one without
// x/y/z or colour fields, or an empty cloud (non-finite values are reported when the frame is built).
RecordedCloud read_recorded_cloud(const std::filesystem::path& file);

}  // namespace sfa::infer
