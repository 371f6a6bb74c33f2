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
//      The cube root starts from an exponent-dividing bit estimate y (≤ 3.2 % off) and takes one
//      Halley step y ← y(y³ + 2t)/(2y³ + t) (cubic convergence: every float t in the cube segment
//      comes out within ±2.1e-5, relative, measured over all of them); no branch (both segments
//      are computed and one selected by a bit mask), so GCC vectorises the loop. One division
//      replaces the two Newton steps of an inverse root (ten multiplications per channel).
// Accuracy against the same formulas in double: each root is within 2.2e-5 (relative, with the
// float rounding of the table and matrix), so |ΔL*| ≤ 116·2.2e-5 = 2.6e-3, and a* and b*, which
// take the difference of two roots erring either way, |Δa*| ≤ 500·4.4e-5 = 0.022 and
// |Δb*| ≤ 200·4.4e-5 = 8.8e-3; measured over every grey and a sampled RGB cube
// (tests/perception/srgb_lab_test.cc): 1.5e-3, 0.012 and 4.7e-3. These are small next to the 8-bit
// rounding (0.2 in L*, 0.5 in a*, b*): 0.2 % of the 2²⁴ colours' bytes differ by one level from
// those of the two-Newton-step root (2.4e-5) it replaced.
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
