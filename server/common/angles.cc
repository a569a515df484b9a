#include "server/common/angles.h"

#include <cmath>

namespace gnbench {

double WrapAngle(double a) {
  constexpr double kTwoPi = 2 * kPi;
  // fmod returns its argument unchanged (exactly) below one turn: skip the call there.
  if (!(std::abs(a) < kTwoPi)) a = std::fmod(a, kTwoPi);
  if (a <= -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}

}  // namespace gnbench
