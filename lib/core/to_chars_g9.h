#pragma once
// The project's text form of a double in CSV files (interfaces.md "Curvature CSV" and
// "Ridges CSV"; docs/curvature.md): printf's "%.9g" — 9 significant digits, correctly
// rounded from the double's exact value (ties to even), trailing zeros removed, scientific
// notation when the decimal exponent is below -4 or at least 9 — without the C locale, and
// with "-0" written as "0".
//
// Same bytes as std::to_chars(first, last, x, std::chars_format::general, 9) (which is
// specified "as if by printf %.9g"), at a fraction of its cost on the values the CSVs hold:
// for |x| in [2^-116, 2^100) (about [1.2e-35, 1.3e30]) the 9 digits come from one product
// x · 10^k in double (10^k the nearest double), whose error (at most 2^-52 relative, 2.3e-7 on
// a 9-digit integer) is far below the distance to a rounding boundary except near a tie or a
// power of ten; those, and every other value, go to std::to_chars. The last 8 digits are
// split SWAR-style in one 64-bit word (a byte per digit), whose zero top bytes count the
// trailing zeros, and laid out with fixed-size copies of that word (≈ 119 instructions a
// number on the curvature CSV of Spot ×2, 134 with session 9's digit-pair table).
// tests/core/test_to_chars_g9.cpp holds the two equal on millions of values.

namespace st {

// Writes x's "%.9g" text at `out` (room for 24 characters; no terminator); returns the end.
// It may also write scratch bytes after the end, within those 24 (fixed-size copies): a
// caller appending to a buffer needs 24 characters of room per number, not just the text's.
char* ToCharsG9(char* out, double x);

}  // namespace st
