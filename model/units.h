// The angle constants every layer uses (files and reports speak degrees, the model radians).
#pragma once

namespace yawlab {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace yawlab
