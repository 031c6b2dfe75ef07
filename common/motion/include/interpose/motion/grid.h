#pragma once
// A regular grid over a p-dimensional parameter space (paper eq. 3) and its
// lookup: (t - origin) / spacing, integer part = cell, remainder = coefficient.
//
// Node (i0, i1, ..., ip-1) has flat index i0 + n0 * (i1 + n1 * (i2 + ...)):
// dimension 0 varies fastest. Corner c of a cell (c in [0, 2^p)) takes the
// upper node in dimension d when bit d of c is set. The pyramid (pyramid.h)
// consumes corners in that order, interpolating dimension 0 first.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "interpose/motion/status.h"

namespace interpose::motion {

inline constexpr std::size_t kMaxGridDimensions = 6;
inline constexpr std::size_t kMaxCorners = std::size_t{1} << kMaxGridDimensions;

struct GridAxis {
  float origin = 0.0f;      // parameter value of node 0
  float spacing = 1.0f;     // > 0, parameter units per node
  std::uint32_t nodes = 2;  // >= 2
  float last() const { return origin + spacing * static_cast<float>(nodes - 1); }
  bool operator==(const GridAxis&) const = default;
};

// Result of a lookup. Outside-grid policy: clamp. Each coordinate is clamped to
// [origin, last]; `outside_mask` bit d is set when dimension d was clamped, so
// the caller always knows the target was not honoured.
struct GridLocation {
  std::uint32_t dimensions = 0;
  std::array<std::uint32_t, kMaxGridDimensions> cell{};  // lower node index per dimension, <= nodes-2
  std::array<float, kMaxGridDimensions> coefficient{};   // u in [0, 1] per dimension
  std::uint32_t outside_mask = 0;
  std::uint32_t base_node = 0;                             // flat index of corner 0
  std::array<std::uint32_t, kMaxCorners> corner_nodes{};  // flat index of each of the 2^p corners

  bool outside() const { return outside_mask != 0; }
  std::uint32_t corner_count() const { return 1u << dimensions; }
  std::span<const float> coefficients() const { return {coefficient.data(), dimensions}; }
};

class RegularGrid {
 public:
  // Validates 1 <= p <= kMaxGridDimensions, finite origins, spacing > 0,
  // nodes >= 2 and a total node count that fits in 32 bits.
  static std::optional<RegularGrid> Create(std::span<const GridAxis> axes, std::string* error);

  std::size_t dimensions() const { return dimensions_; }
  const GridAxis& axis(std::size_t d) const { return axes_[d]; }
  std::span<const GridAxis> axes() const { return {axes_.data(), dimensions_}; }
  std::uint32_t node_count() const { return node_count_; }
  std::uint32_t stride(std::size_t d) const { return strides_[d]; }

  std::uint32_t flat_index(std::span<const std::uint32_t> node) const;
  // Parameter value of a node.
  void node_parameter(std::uint32_t flat, std::span<float> out) const;

  // Lookup with the clamp policy. Fails (leaves *out unspecified) only when the
  // target has the wrong dimension count or a non-finite coordinate.
  JobStatus Locate(std::span<const float> target, GridLocation* out) const;

  bool operator==(const RegularGrid&) const = default;

 private:
  RegularGrid() = default;
  std::size_t dimensions_ = 0;
  std::array<GridAxis, kMaxGridDimensions> axes_{};
  std::array<std::uint32_t, kMaxGridDimensions> strides_{};
  std::uint32_t node_count_ = 0;
};

}  // namespace interpose::motion
