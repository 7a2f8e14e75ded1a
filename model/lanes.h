// Lanes for the tire loop of the model: the same code evaluates one wheel (a lane of any scalar:
// double, ceres::Jet) or, on double, both wheels of an axle at once (a pair of doubles in one SSE
// register, GCC's vector extension, which Clang shares).
//
// Contract. Every operation on a pair is the scalar operation on each lane, with the same IEEE
// rounding (+ - * / and sqrt are correctly rounded either way), so a pair gives each wheel's value
// to the bit. A choice between two values (Choose) evaluates only the chosen one on a scalar and
// both on a pair, keeping each lane's: the unchosen one may be infinite or NaN there, never seen.
#pragma once

#include <cmath>
#include <type_traits>

namespace yawlab {

#if defined(__GNUC__) && (defined(__SSE2__) || defined(__aarch64__))
#define YAWLAB_HAVE_DOUBLE_PAIRS 1
using DoublePair = double __attribute__((vector_size(16)));
#else
#define YAWLAB_HAVE_DOUBLE_PAIRS 0
#endif

// How many wheels of an axle the tire loop evaluates at once on scalar T, and the lane type.
template <class T>
struct TireLanes {
  static constexpr int kCount = 1;
  using Lane = T;
};
#if YAWLAB_HAVE_DOUBLE_PAIRS
template <>
struct TireLanes<double> {
  static constexpr int kCount = 2;
  using Lane = DoublePair;
};
#endif

// The scalar of a lane: itself, or double for a pair.
template <class L>
struct LaneScalar {
  using type = L;
};
#if YAWLAB_HAVE_DOUBLE_PAIRS
template <>
struct LaneScalar<DoublePair> {
  using type = double;
};
#endif

// Scalars: one lane.
template <class L>
inline L LaneAbs(const L& x) {
  using std::abs;
  return abs(x);
}
template <class L>
inline L LaneSqrt(const L& x) {
  using std::sqrt;
  return sqrt(x);
}
template <class Chosen, class Other>
inline auto Choose(bool condition, Chosen chosen, Other other) {
  return condition ? chosen() : other();
}
inline bool BothTrue(bool a, bool b) { return a && b; }  // lanes of two comparisons
// Every lane x.
template <class L, class S>
inline L Broadcast(const S& x) {
  if constexpr (std::is_same_v<L, S>) {
    return x;
  } else {
    return L{x, x};
  }
}
// Lane k.
template <class L>
inline auto LaneAt(const L& lanes, int k) {
  if constexpr (std::is_same_v<typename LaneScalar<L>::type, L>) {
    (void)k;
    return lanes;
  } else {
    return lanes[k];
  }
}
// The larger of a and b in every lane (b when they compare false, as a > b ? a : b).
template <class L, class S>
inline L LaneMax(const L& a, const S& b) {
  return Choose(
      a > b, [&] { return a; }, [&] { return Broadcast<L>(b); });
}
// The lanes of a scalar array from index first, and back.
template <class L, class T>
inline L LoadLanes(const T* values, int first) {
  if constexpr (std::is_same_v<L, T>) {
    return values[first];
  } else {
    return L{values[first], values[first + 1]};
  }
}
template <class L, class T>
inline void StoreLanes(const L& lanes, int first, T* values) {
  if constexpr (std::is_same_v<L, T>) {
    values[first] = lanes;
  } else {
    values[first] = lanes[0];
    values[first + 1] = lanes[1];
  }
}

#if YAWLAB_HAVE_DOUBLE_PAIRS
using LaneMask = decltype(DoublePair{} < DoublePair{});  // a comparison's lanes: 0 or -1

inline DoublePair LaneAbs(const DoublePair& x) {
  const LaneMask magnitude = {0x7fffffffffffffff, 0x7fffffffffffffff};  // all but the sign bit
  return reinterpret_cast<DoublePair>(reinterpret_cast<LaneMask>(x) & magnitude);
}
inline DoublePair LaneSqrt(const DoublePair& x) {
#if defined(__SSE2__)
  return __builtin_ia32_sqrtpd(x);
#else
  return DoublePair{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
inline LaneMask BothTrue(const LaneMask& a, const LaneMask& b) { return a & b; }
template <class Chosen, class Other>
inline DoublePair Choose(const LaneMask& condition, Chosen chosen, Other other) {
  const DoublePair a = chosen(), b = other();
  return condition ? a : b;
}
#endif

}  // namespace yawlab
