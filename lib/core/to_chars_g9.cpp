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
  if (!(a >= 1e-35 && a <= 1e30)) return false;  // 8 - e10 below stays in [-22, 44]
  // a in [2^b, 2^(b+1)) with b its unbiased binary exponent (a is normal here);
  // floor(log10(a)) is floor(b · log10(2)) or one more; 78913 / 2^18 is log10(2) to within
  // 2e-7, exact as a floor for |b| < 1650 (the arithmetic shift floors negative products).
  const int b = static_cast<int>((std::bit_cast<std::uint64_t>(a) >> 52) & 0x7ff) - 1023;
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

// "00" to "99": two digits per table read.
constexpr char kDigitPairs[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// m (in [1e8, 1e9)) as 9 ASCII digits at d[0..8].
void NineDigitChars(std::uint32_t m, char* d) {
  d[0] = static_cast<char>('0' + m / 100000000);
  m %= 100000000;
  const std::uint32_t hi = m / 10000, lo = m % 10000;
  std::memcpy(d + 1, kDigitPairs + 2 * (hi / 100), 2);
  std::memcpy(d + 3, kDigitPairs + 2 * (hi % 100), 2);
  std::memcpy(d + 5, kDigitPairs + 2 * (lo / 100), 2);
  std::memcpy(d + 7, kDigitPairs + 2 * (lo % 100), 2);
}

}  // namespace

// The text is laid out with fixed-size copies (no length-dependent memcpy calls): each may
// write past the returned end, within the 24 characters the caller provides (the longest
// fast-path text, "-0.000123456789" style, plus the copies' overhang is 18).
char* ToCharsG9(char* out, double x) {
  if (x == 0) {  // also -0
    *out = '0';
    return out + 1;
  }
  std::uint32_t m = 0;
  int e = 0;
  if (!NineDigits(std::fabs(x), &m, &e)) return Fallback(out, x);
  char d[17] = {};  // 9 digits, then 8 bytes the fixed-size copies may read
  NineDigitChars(m, d);
  int nd = 9;                     // significant digits left after removing trailing zeros
  while (d[nd - 1] == '0') --nd;  // d[0] is not '0'
  char* p = out;
  *p = '-';
  p += x < 0;
  if (e >= 0 && e < 9) {  // fixed notation, point after digit e (none when nd <= e + 1)
    std::memcpy(p, d, 9);
    if (nd <= e + 1) return p + e + 1;
    p[e + 1] = '.';
    std::memcpy(p + e + 2, d + e + 1, 8);
    return p + nd + 1;
  }
  if (e < 0 && e >= -4) {  // fixed notation "0.", -e - 1 zeros, the digits
    std::memcpy(p, "0.000000", 8);
    std::memcpy(p + 1 - e, d, 9);
    return p + 1 - e + nd;
  }
  p[0] = d[0];  // scientific: d.dddde±XX
  if (nd > 1) {
    p[1] = '.';
    std::memcpy(p + 2, d + 1, 8);
    p += nd + 1;
  } else {
    p += 1;
  }
  *p++ = 'e';
  *p++ = e < 0 ? '-' : '+';
  const int ae = e < 0 ? -e : e;
  if (ae >= 100) *p++ = static_cast<char>('0' + ae / 100);
  std::memcpy(p, kDigitPairs + 2 * (ae % 100), 2);
  return p + 2;
}

}  // namespace st
