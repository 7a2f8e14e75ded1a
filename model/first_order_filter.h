// The blend factor of a first-order lag sampled with a zero-order hold,
//   y[k+1] = y[k] + (1 - exp(-dt/tau)) * (u[k] - y[k]),
// exact for an input held over the sample. The exp is recomputed only when dt or tau change:
// every filter in the controllers runs once per sample, and exp is their dominant cost.
#pragma once

#include <cmath>

namespace yawlab {

class FirstOrderBlend {
 public:
  double operator()(double dt_s, double tau_s) {
    if (dt_s != dt_s_ || tau_s != tau_s_) {
      dt_s_ = dt_s;
      tau_s_ = tau_s;
      blend_ = tau_s > 0.0 ? 1.0 - std::exp(-dt_s / tau_s) : 1.0;
    }
    return blend_;
  }

 private:
  double dt_s_ = -1.0, tau_s_ = -1.0, blend_ = 1.0;
};

}  // namespace yawlab
