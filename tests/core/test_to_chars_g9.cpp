// ToCharsG9 (core/to_chars_g9.h) against the standard library's "%.9g": the same bytes on
// random doubles of every magnitude, on values near ties and powers of ten (where its fast
// path must give way), and against snprintf on a sample (the C library's own printf).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "core/to_chars_g9.h"

namespace st {
namespace {

std::string Reference(double x) {
  if (x == 0) x = 0;  // "-0" is written as "0"
  char b[64];
  auto r = std::to_chars(b, b + sizeof b, x, std::chars_format::general, 9);
  return std::string(b, r.ptr);
}

std::string Ours(double x) {
  char b[24];
  return std::string(b, ToCharsG9(b, x));
}

double FromBits(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

TEST(ToCharsG9, RandomBitPatternsOfEveryMagnitude) {
  std::mt19937_64 rng(20);
  int mismatches = 0;
  for (int i = 0; i < 2'000'000 && mismatches < 10; ++i) {
    const double x = FromBits(rng());
    if (Ours(x) != Reference(x)) {
      ++mismatches;
      ADD_FAILURE() << Reference(x) << " vs " << Ours(x);
    }
  }
}

TEST(ToCharsG9, CurvatureLikeValues) {
  // Exponents -40..40 (the fast path's range and past both ends), both signs.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> mant(1.0, 10.0);
  std::uniform_int_distribution<int> ex(-40, 40);
  int mismatches = 0;
  for (int i = 0; i < 3'000'000 && mismatches < 10; ++i) {
    double x = mant(rng) * std::pow(10.0, ex(rng));
    if (rng() & 1) x = -x;
    if (Ours(x) != Reference(x)) {
      ++mismatches;
      ADD_FAILURE() << Reference(x) << " vs " << Ours(x);
    }
  }
}

TEST(ToCharsG9, TiesPowersOfTenAndNeighbours) {
  // Decimals with 10 significant digits ending in 5 (ties or their nearest doubles), 9-digit
  // values, powers of ten and 999999999·10^k, each with its neighbours a few ulps away.
  std::mt19937_64 rng(5);
  // The fast path's binary range [2^-116, 2^100) and its ends, too.
  std::vector<double> base = {1,   10,  0.1, 1e-5, 1e-4, 1e8, 1e9, 1e-35, 1e30, 0.5, 2.5,
                              std::ldexp(1.0, -116), std::ldexp(1.0, 100), std::ldexp(1.5, 99),
                              std::ldexp(1.5, -117)};
  for (int k = -36; k <= 31; ++k) {
    base.push_back(std::pow(10.0, k));
    base.push_back(999999999.0 * std::pow(10.0, k - 8));
    base.push_back(999999999.5 * std::pow(10.0, k - 8));
  }
  for (int i = 0; i < 20000; ++i) {
    const long long m = 100000000 + static_cast<long long>(rng() % 900000000);
    const int k = static_cast<int>(rng() % 60) - 30;
    base.push_back((static_cast<double>(m) + 0.5) * std::pow(10.0, k));
    base.push_back(static_cast<double>(m) * std::pow(10.0, k));
    std::string s = std::to_string(m) + "5e" + std::to_string(k);
    double d = 0;
    std::from_chars(s.data(), s.data() + s.size(), d);
    base.push_back(d);
  }
  for (double b : base)
    for (int step = -3; step <= 3; ++step) {
      double x = b;
      for (int s = 0; s < std::abs(step); ++s)
        x = std::nextafter(x, step < 0 ? 0.0 : std::numeric_limits<double>::infinity());
      ASSERT_EQ(Ours(x), Reference(x)) << b << " step " << step;
      ASSERT_EQ(Ours(-x), Reference(-x)) << b << " step " << step;
    }
}

TEST(ToCharsG9, SpecialValuesAndPrintf) {
  for (double x : {0.0, -0.0, std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::min()})
    EXPECT_EQ(Ours(x), Reference(x)) << x;
  EXPECT_EQ(Ours(-0.0), "0");
  EXPECT_EQ(Ours(0.1), "0.1");
  EXPECT_EQ(Ours(-1.0 / 3), "-0.333333333");
  EXPECT_EQ(Ours(123456789012.0), "1.23456789e+11");
  EXPECT_EQ(Ours(0.0000123), "1.23e-05");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> ex(-30, 30);
  for (int i = 0; i < 100000; ++i) {
    const double x = mant(rng) * std::pow(10.0, ex(rng));
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", x);
    ASSERT_EQ(Ours(x), x == 0 ? std::string("0") : std::string(b)) << b;
  }
}

}  // namespace
}  // namespace st
