#pragma once
// The byte format fuzz_shape reads a ShapeSpec from, and its inverse, which make_seeds uses to turn the
// bundled scenarios' shapes into seed inputs. Fields in ShapeSpec order; an input that ends early leaves
// the remaining fields at their defaults (the paper's circle), so short inputs stay near valid shapes.
//
//   kind     1 byte, taken modulo the number of kinds
//   doubles  1 tag byte, then by tag % 4:
//              0: 8 bytes, the IEEE-754 bit pattern (NaN, infinities, subnormals all reachable)
//              1: 1 byte, an index into kSpecialValues
//              2: 2 bytes, a signed 16-bit integer times 1e-4 m (lengths up to +-3.3 m)
//              3: 1 byte, a signed 8-bit integer (small whole numbers: exponents, scales)
//   ints     4 bytes, little-endian two's complement (lobes, degree: any value, huge ones included)
//   points   1 byte count, taken modulo kMaxPoints + 1, then x and y of each as doubles
//   sigma    1 double: the parameter at which point() and tangent() are evaluated
#include "core/shape.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace rheo::fuzz {

inline constexpr int kShapeKinds = 6;  // ShapeKind::Circle ... ShapeKind::BSpline
inline constexpr int kMaxPoints = 64;  // more control points find nothing new and only slow each run
inline constexpr double kSpecialValues[] = {0.0,
                                            -0.0,
                                            1.0,
                                            -1.0,
                                            0.04,
                                            0.05,
                                            0.032,
                                            1e-300,
                                            -1e-300,
                                            1e300,
                                            -1e300,
                                            std::numeric_limits<double>::min(),
                                            std::numeric_limits<double>::denorm_min(),
                                            std::numeric_limits<double>::max(),
                                            std::numeric_limits<double>::lowest(),
                                            std::numeric_limits<double>::epsilon(),
                                            std::numeric_limits<double>::infinity(),
                                            -std::numeric_limits<double>::infinity(),
                                            std::numeric_limits<double>::quiet_NaN()};
inline constexpr std::size_t kSpecialCount = sizeof(kSpecialValues) / sizeof(kSpecialValues[0]);

class ShapeInput {
public:
  ShapeInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }

  void readByte(std::uint8_t& out) {
    if (!empty()) out = data_[pos_++];
  }
  void readInt(int& out) {
    if (size_ - pos_ < 4 || empty()) {
      pos_ = size_;
      return;
    }
    std::uint32_t u = 0;
    for (int k = 0; k < 4; ++k) u |= static_cast<std::uint32_t>(data_[pos_++]) << (8 * k);
    std::int32_t v = 0;
    std::memcpy(&v, &u, sizeof v);
    out = v;
  }
  void readDouble(double& out) {
    std::uint8_t tag = 0;
    if (empty()) return;
    readByte(tag);
    switch (tag % 4) {
      case 0:
        if (size_ - pos_ >= 8) {
          std::memcpy(&out, data_ + pos_, 8);
          pos_ += 8;
        } else {
          pos_ = size_;
        }
        break;
      case 1: {
        std::uint8_t index = 0;
        readByte(index);
        out = kSpecialValues[index % kSpecialCount];
        break;
      }
      case 2:
        if (size_ - pos_ >= 2) {
          const std::int16_t v = static_cast<std::int16_t>(data_[pos_] | (data_[pos_ + 1] << 8));
          pos_ += 2;
          out = v * 1e-4;
        } else {
          pos_ = size_;
        }
        break;
      default: {
        std::uint8_t b = 0;
        readByte(b);
        out = static_cast<std::int8_t>(b);
        break;
      }
    }
  }

private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Reads a shape and the evaluation parameter sigma.
inline ShapeSpec decodeShape(const std::uint8_t* data, std::size_t size, double* sigma) {
  ShapeInput in(data, size);
  ShapeSpec spec;
  std::uint8_t kind = 0;
  in.readByte(kind);
  spec.kind = static_cast<ShapeKind>(kind % kShapeKinds);
  in.readDouble(spec.radius);
  in.readDouble(spec.a);
  in.readDouble(spec.b);
  in.readDouble(spec.exponent);
  in.readInt(spec.lobes);
  in.readDouble(spec.amplitude);
  in.readInt(spec.degree);
  in.readDouble(spec.center.x());
  in.readDouble(spec.center.y());
  in.readDouble(spec.rotation);
  in.readDouble(spec.scale);
  std::uint8_t count = 0;
  in.readByte(count);
  for (int k = 0; k < count % (kMaxPoints + 1) && !in.empty(); ++k) {
    Vec2 p = Vec2::Zero();
    in.readDouble(p.x());
    in.readDouble(p.y());
    spec.points.push_back(p);
  }
  *sigma = 0.25;
  in.readDouble(*sigma);
  return spec;
}

/// The bytes decodeShape reads back as spec (doubles as bit patterns, so exactly). Points beyond
/// kMaxPoints are dropped.
inline std::vector<std::uint8_t> encodeShape(const ShapeSpec& spec, double sigma) {
  std::vector<std::uint8_t> out;
  auto putDouble = [&out](double v) {
    out.push_back(0);
    std::uint8_t bytes[8];
    std::memcpy(bytes, &v, 8);
    out.insert(out.end(), bytes, bytes + 8);
  };
  auto putInt = [&out](int v) {
    std::uint32_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(u >> (8 * k)));
  };
  out.push_back(static_cast<std::uint8_t>(spec.kind));
  putDouble(spec.radius);
  putDouble(spec.a);
  putDouble(spec.b);
  putDouble(spec.exponent);
  putInt(spec.lobes);
  putDouble(spec.amplitude);
  putInt(spec.degree);
  putDouble(spec.center.x());
  putDouble(spec.center.y());
  putDouble(spec.rotation);
  putDouble(spec.scale);
  const std::size_t count = std::min(spec.points.size(), static_cast<std::size_t>(kMaxPoints));
  out.push_back(static_cast<std::uint8_t>(count));
  for (std::size_t k = 0; k < count; ++k) {
    putDouble(spec.points[k].x());
    putDouble(spec.points[k].y());
  }
  putDouble(sigma);
  return out;
}

}  // namespace rheo::fuzz
