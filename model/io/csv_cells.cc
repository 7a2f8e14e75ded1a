// CSV cells as the writers write them (model/io/csv.h): numbers, the bytes of printf "%.9g", and
// free text.
//
// For numbers std::to_chars with a precision writes those bytes exactly, but slowly: the 40 000
// cells of a trace (800 rows, 51 columns) were a quarter of `yawlab simulate`'s instructions. Most
// cells take a short path instead: the value scaled by an exact power of ten to nine integer
// digits (one rounding), rounded to an integer, and the digits laid out as %g lays them out. A
// scaled value within 1e-6 of a rounding tie (where the scaling's rounding could decide it) and
// magnitudes the exact powers of ten do not reach go to std::to_chars. tests/model/io/csv_test.cc
// compares the result with snprintf's.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "model/io/csv.h"

namespace yawlab {
namespace {

constexpr int kDigits = 9;  // significant digits
// 10^0 .. 10^22, every one exact in a double.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kMaxPow10 = 22;
// "00", "01", ..., "99".
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// |value| * 10^k with one rounding; false when 10^|k| is not exact.
bool Scale(double magnitude, int k, double* scaled) {
  if (k > kMaxPow10 || k < -kMaxPow10) return false;
  *scaled = k >= 0 ? magnitude * kPow10[k] : magnitude / kPow10[-k];
  return true;
}

// Writes "%.9g" of the finite, non-zero `value` to `buffer` (at least 16 chars); the length, or 0
// when the short path cannot decide the rounding (the caller then uses std::to_chars).
size_t FormatShort(double value, char* buffer) {
  const double magnitude = std::fabs(value);
  uint64_t bits = 0;
  std::memcpy(&bits, &magnitude, sizeof bits);
  const int binary_exponent = static_cast<int>(bits >> 52) - 1023;
  // The decimal exponent X of |value| (10^X <= |value| < 10^(X+1)): this estimate, floor(e2 *
  // log10(2)) in integers (78913 / 2^18), or one more.
  int exponent = (binary_exponent * 78913) >> 18;
  double scaled = 0.0;  // |value| * 10^(8 - X): nine digits before the point
  for (int attempt = 0;; ++attempt) {
    if (attempt == 3 || !Scale(magnitude, kDigits - 1 - exponent, &scaled)) return 0;
    if (scaled < 1e8) {
      --exponent;
    } else if (scaled >= 1e9) {
      ++exponent;
    } else {
      break;
    }
  }
  // scaled < 2^30, so its fraction is exact and it is within 2^-24 of the true product: only a
  // fraction near 1/2 leaves the rounding in doubt.
  const uint32_t whole = static_cast<uint32_t>(scaled);  // the floor: scaled > 0
  const double fraction = scaled - whole;
  if (std::fabs(fraction - 0.5) <= 1e-6) return 0;
  uint32_t n = whole + (fraction > 0.5 ? 1 : 0);
  if (n == 1000000000u) {  // rounded up to the next power of ten
    n = 100000000u;
    ++exponent;
  }
  // The nine digits in fixed point: t / 2^57 = n / 10^8 to within n * 0.25 / 2^57 < 10^-8 / 5,
  // so each multiplication by 100 brings the next two digits above the point exactly.
  constexpr uint64_t kFraction = (uint64_t{1} << 57) - 1;
  char digits[kMaxCsvNumberChars] = {};    // nine digits; the reads below run past them
  uint64_t t = uint64_t{n} * 1441151881u;  // ceil(2^57 / 10^8)
  digits[0] = static_cast<char>('0' + (t >> 57));
  for (int i = 1; i < kDigits; i += 2) {
    t = (t & kFraction) * 100;
    std::memcpy(&digits[i], &kDigitPairs[2 * (t >> 57)], 2);
  }
  // %g drops the trailing zeros: digits 1-8 as one little-endian word, a zero byte for each '0'.
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__);
  uint64_t word = 0;
  std::memcpy(&word, &digits[1], sizeof word);
  word ^= 0x3030303030303030u;
  const int length = word == 0 ? 1 : kDigits - __builtin_clzll(word) / 8;

  // The layouts copy whole words and then set the length: every byte they touch is within
  // kMaxCsvNumberChars of `buffer` (at most 19 bytes).
  char* out = buffer;
  if (value < 0) *out++ = '-';
  if (exponent < -4 || exponent >= kDigits) {  // d.ddde+XX
    out[0] = digits[0];
    out[1] = '.';
    std::memcpy(out + 2, &digits[1], 8);
    out += length > 1 ? length + 1 : 1;
    *out++ = 'e';
    *out++ = exponent < 0 ? '-' : '+';
    const int e = exponent < 0 ? -exponent : exponent;  // at most 30 here
    *out++ = static_cast<char>('0' + e / 10);
    *out++ = static_cast<char>('0' + e % 10);
  } else if (exponent >= 0) {  // ddd.ddd: X + 1 digits before the point
    std::memcpy(out, digits, 9);
    out[exponent + 1] = '.';
    std::memcpy(out + exponent + 2, &digits[exponent + 1], 8);
    out += length > exponent + 1 ? length + 1 : exponent + 1;
  } else {  // 0.000ddd
    std::memcpy(out, "0.000000", 8);
    std::memcpy(out + 1 - exponent, digits, 9);
    out += 1 - exponent + length;
  }
  return static_cast<size_t>(out - buffer);
}

}  // namespace

char* WriteCsvNumber(double value, char* out) {
  if (std::isnan(value)) return out;
  if (value == 0.0) {
    if (std::signbit(value)) *out++ = '-';
    *out++ = '0';
    return out;
  }
  const size_t length = std::isfinite(value) ? FormatShort(value, out) : 0;
  if (length > 0) return out + length;
  // "%.9g" needs at most 16 chars: -1.23456789e-308.
  return std::to_chars(out, out + kMaxCsvNumberChars, value, std::chars_format::general, kDigits)
      .ptr;
}

void AppendCsvNumber(double value, std::string* out) {
  char buffer[kMaxCsvNumberChars];
  out->append(buffer, static_cast<size_t>(WriteCsvNumber(value, buffer) - buffer));
}

std::string FormatCsvNumber(double value) {
  std::string out;
  AppendCsvNumber(value, &out);
  return out;
}

std::string CsvText(std::string s) {
  for (char& c : s) {
    if (c == ',' || c == '\n') c = ';';
  }
  return s;
}

}  // namespace yawlab
