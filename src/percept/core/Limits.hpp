#pragma once
/// The largest inputs percept accepts, in one place, each with its reason. Readers check these
/// before they allocate, so a small hostile file (a header declaring 13000 x 13000 points, a
/// 1 MB PNG that decodes to 23170² pixels) is a clear error, never gigabytes of memory.
/// docs/reliability.md lists where each is checked.

#include <cstddef>
#include <cstdint>

namespace percept::limits {

/// Pixels of one image (color, depth, IR, label): 100 MP. An 8K video frame is 33 MP, the
/// largest depth sensors 1 MP; a 16-bit image this size is 200 MB.
inline constexpr std::int64_t kMaxImagePixels = 100'000'000;
/// One side of an image: 65535 px (PNG's and TIFF's practical bound; any camera is far below).
inline constexpr int kMaxImageSide = 65535;
/// Points of one cloud: 100 M (xyz + intensity: 1.6 GB). A 4K depth frame has 8.3 M points, a
/// 128-beam lidar frame 2.6 M; fused maps of this size still fit.
inline constexpr std::int64_t kMaxCloudPoints = 100'000'000;
/// Elements of one network tensor or weight: 2^28 (1 GB of floats). MoveNet's largest weight
/// holds 0.3 M, PoseNet's 0.5 M.
inline constexpr std::int64_t kMaxTensorElements = std::int64_t{1} << 28;
/// Bytes of one model file (TF.js shards, SVMs, forests): 1 GB; percept's largest is 9.4 MB.
inline constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t{1} << 30;
/// LZF (PCD binary_compressed) expands at most ~132x: a 2-byte back reference copies up to 264
/// bytes. A header claiming more than this from its compressed size is corrupt.
inline constexpr std::uint64_t kMaxLzfExpansion = 132;

}  // namespace percept::limits
