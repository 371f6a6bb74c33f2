#pragma once
// sRGB (8 bits per channel) to CIELAB in single precision, one row at a time and vectorised: the
// conversion behind lab_colour.h's ToLab8 (which replaces cv::cvtColor, half the labelling time).
//
// The formulas, per pixel with channel bytes c ∈ {R, G, B}:
//   1. Decoding (IEC 61966-2-1): v = c/255; linear = v/12.92 for v ≤ 0.04045, else
//      ((v + 0.055)/1.055)^2.4 — a 256-entry table, computed in double and rounded to float.
//   2. CIE XYZ from the linear values by the standard's matrix, each row divided by the D65 white
//      (Xn, Yn, Zn) = the matrix times (1, 1, 1) = (0.9505, 1, 1.0890), so greys have a* = b* = 0:
//        X = 0.4124 R + 0.3576 G + 0.1805 B,  Y = 0.2126 R + 0.7152 G + 0.0722 B,
//        Z = 0.0193 R + 0.1192 G + 0.9505 B.
//   3. CIE 15: f(t) = t^(1/3) for t > (6/29)³, else t/(3·(6/29)²) + 4/29;
//      L* = 116 f(Y/Yn) − 16,  a* = 500 (f(X/Xn) − f(Y/Yn)),  b* = 200 (f(Y/Yn) − f(Z/Zn)).
//      The cube root is t·r² with r = t^(−1/3) from an exponent-dividing bit estimate (≤ 3.5 %
//      off) and two Newton steps r ← r(4 − t r³)/3 (relative error e → 2e²: 3.5e-2, 2.5e-3,
//      1.2e-5); no division, no branch (both segments are computed and one selected by a bit
//      mask), so GCC vectorises the loop.
// Accuracy against the same formulas in double: the root is at most 2.4e-5 (relative) low, which
// gives |ΔL*| ≤ 116·2.5e-5 = 2.9e-3, |Δa*| ≤ 500·2.5e-5 = 0.0125, |Δb*| ≤ 200·2.5e-5 = 5e-3
// (float rounding of the table, matrix and steps adds a few 1e-7); measured over every grey and
// a sampled RGB cube (tests/perception/srgb_lab_test.cc): 0.0025, 0.011 and 0.0043. A third
// Newton step (four more multiplications per channel) would leave float rounding only; the two
// steps' error is small next to the 8-bit rounding (0.2 in L*, 0.5 in a*, b*).
//
// On x86-64 GCC builds an AVX2 clone of the kernel next to the baseline one and picks it at load
// time; neither uses fused multiply-add (GCC's avx2 target has no FMA), so both give the same
// bits.

#include <cstdint>

namespace hapnav::perception {

/// CIE L*a*b* (D65, L* ∈ [0, 100]) of n ≥ 0 sRGB8 pixels `rgb` (3 bytes each, R first), in
/// single precision as above, written to l[i], a[i], b[i]. Outputs must not overlap the input (in
/// all three functions).
void SrgbToLabRow(const std::uint8_t* rgb, int n, float* l, float* a, float* b);

/// The same pixels as 8-bit Lab (lab_colour.h): L8 = round(L*·255/100), a8 = round(a*) + 128,
/// b8 = round(b*) + 128, a* and b* clipped to [−128, 127]; 3 bytes per pixel into `lab`.
void SrgbToLab8Row(const std::uint8_t* rgb, int n, std::uint8_t* lab);

/// The same bytes as SrgbToLab8Row, as three planes: l8[i], a8[i], b8[i].
void SrgbToLab8Planes(const std::uint8_t* rgb, int n, std::uint8_t* l8, std::uint8_t* a8, std::uint8_t* b8);

}  // namespace hapnav::perception
