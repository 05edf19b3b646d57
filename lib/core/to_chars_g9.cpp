#include "core/to_chars_g9.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace st {
namespace {

// 10^k for k in [-22, 44], the nearest doubles (exact for 0 <= k <= 22).
constexpr double kPow10[67] = {
    1e-22, 1e-21, 1e-20, 1e-19, 1e-18, 1e-17, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9,
    1e-8,  1e-7,  1e-6,  1e-5,  1e-4,  1e-3,  1e-2,  1e-1,  1e0,   1e1,   1e2,   1e3,   1e4,   1e5,
    1e6,   1e7,   1e8,   1e9,   1e10,  1e11,  1e12,  1e13,  1e14,  1e15,  1e16,  1e17,  1e18,  1e19,
    1e20,  1e21,  1e22,  1e23,  1e24,  1e25,  1e26,  1e27,  1e28,  1e29,  1e30,  1e31,  1e32,  1e33,
    1e34,  1e35,  1e36,  1e37,  1e38,  1e39,  1e40,  1e41,  1e42,  1e43,  1e44};

// a · 10^k: one product with the nearest double to 10^k, so a relative error of at most
// 2^-52 (the power's rounding and the product's).
double Scale(double a, int k) {
  return a * kPow10[k + 22];
}

char* Fallback(char* out, double x) {
  return std::to_chars(out, out + 24, x, std::chars_format::general, 9).ptr;
}

// The 9 significant digits of a (> 0) as an integer m in [1e8, 1e9) and the decimal exponent
// e (a ≈ m · 10^(e-8)), correctly rounded; false when the fast product cannot decide.
bool NineDigits(double a, std::uint32_t* m, int* e) {
  // a in [2^b, 2^(b+1)) with b its unbiased binary exponent; floor(log10(a)) is
  // floor(b · log10(2)) or one more; 78913 / 2^18 is log10(2) to within 2e-7, exact as a
  // floor for |b| < 1650 (the arithmetic shift floors negative products).
  const int b = static_cast<int>((std::bit_cast<std::uint64_t>(a) >> 52) & 0x7ff) - 1023;
  // a in [2^-116, 2^100) (about [1.2e-35, 1.3e30]; normal, finite): 8 - e10 below stays in
  // [-22, 44]. One unsigned comparison.
  if (static_cast<unsigned>(b + 116) >= 216u) return false;
  int e10 = (b * 78913) >> 18;
  double q = Scale(a, 8 - e10);
  if (q >= 1e9) {
    ++e10;
    q = Scale(a, 8 - e10);
  }
  // q is within 2.3e-7 of the exact a · 10^(8-e10): away from the ends of [1e8, 1e9) and
  // from a tie, rounding q rounds the exact value.
  constexpr double kSlack = 1e-6;
  if (!(q >= 1e8 + kSlack && q < 1e9 - kSlack)) return false;
  const std::uint32_t f = static_cast<std::uint32_t>(q);  // floor: q > 0
  const double frac = q - f;
  if (std::fabs(frac - 0.5) < kSlack) return false;
  std::uint32_t r = f + (frac > 0.5 ? 1u : 0u);
  if (r == 1000000000u) {
    r = 100000000u;
    ++e10;
  }
  *m = r;
  *e = e10;
  return true;
}

// r (< 10^8) as its 8 decimal digits, one per byte, the most significant in the lowest byte
// (memory order), as values 0..9: SWAR, each step on all lanes of one 64-bit word. Split in
// two 4-digit halves (32-bit lanes), each half in two 2-digit quarters (16-bit lanes), each
// quarter in two digits (8-bit lanes); x / 100 as (x · 10486) >> 20 (exact for x < 43699) and
// x / 10 as (x · 103) >> 10 (exact for x < 179), masked to the lane so that no lane's bits
// reach the next.
static_assert(std::endian::native == std::endian::little, "the digit word is stored byte by byte");
std::uint64_t EightDigits(std::uint32_t r) {
  const std::uint64_t halves = r / 10000 | static_cast<std::uint64_t>(r % 10000) << 32;
  const std::uint64_t hundreds = (halves * 10486) >> 20 & 0x0000007f0000007full;
  const std::uint64_t quarters = hundreds | (halves - hundreds * 100) << 16;
  const std::uint64_t tens = (quarters * 103) >> 10 & 0x000f000f000f000full;
  return tens | (quarters - tens * 10) << 8;
}

}  // namespace

// The text is laid out with fixed-size 8-byte copies of the digit word (no length-dependent
// memcpy calls): each may write past the returned end, within the 24 characters the caller
// provides (the longest fast-path text, "-0.000123456789" style, plus the copies' overhang is
// 18).
char* ToCharsG9(char* out, double x) {
  if (x == 0) {  // also -0
    *out = '0';
    return out + 1;
  }
  std::uint32_t m = 0;
  int e = 0;
  if (!NineDigits(std::fabs(x), &m, &e)) return Fallback(out, x);
  const std::uint32_t lead = m / 100000000;  // 1..9
  const std::uint64_t digits = EightDigits(m - lead * 100000000);
  // Significant digits after removing trailing zeros: the zero bytes at the word's top.
  const int nd = digits ? 9 - (std::countl_zero(digits) >> 3) : 1;
  const std::uint64_t text = digits + 0x3030303030303030ull;  // the 8 digits as ASCII
  char* p = out;
  *p = '-';
  p += x < 0;
  const char first = static_cast<char>('0' + lead);
  if (e >= 0 && e < 9) {  // fixed notation, point after digit e (none when nd <= e + 1)
    p[0] = first;
    std::memcpy(p + 1, &text, 8);
    if (nd <= e + 1) return p + e + 1;
    p[e + 1] = '.';
    const std::uint64_t rest = text >> (8 * e);  // e <= 7 here: the digits after the point
    std::memcpy(p + e + 2, &rest, 8);
    return p + nd + 1;
  }
  if (e < 0 && e >= -4) {  // fixed notation "0.", -e - 1 zeros, the digits
    std::memcpy(p, "0.000000", 8);
    p[1 - e] = first;
    std::memcpy(p + 2 - e, &text, 8);
    return p + 1 - e + nd;
  }
  p[0] = first;  // scientific: d.dddde±XX
  if (nd > 1) {
    p[1] = '.';
    std::memcpy(p + 2, &text, 8);
    p += nd + 1;
  } else {
    p += 1;
  }
  *p++ = 'e';
  *p++ = e < 0 ? '-' : '+';
  const int ae = e < 0 ? -e : e;
  if (ae >= 100) *p++ = static_cast<char>('0' + ae / 100);
  p[0] = static_cast<char>('0' + ae % 100 / 10);
  p[1] = static_cast<char>('0' + ae % 10);
  return p + 2;
}

}  // namespace st
