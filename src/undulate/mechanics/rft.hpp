#pragma once

#include <string>

namespace undulate::mechanics {

/// Li, Zhang & Goldman 2013 vertical-plane resistive force theory coefficients (N/cm³) for a plate
/// at attack angle β and intrusion angle γ (science.md §3).
struct RftCoefficients {
  double a00, a10, b11, b01, bm11, c11, c01, cm11, d10;
};

/// The generic coefficients (multiply by the medium's scaling factor ζ) and two poppy-seed media.
RftCoefficients rft_generic(double scale = 1.0);
RftCoefficients rft_poppy_loose();
RftCoefficients rft_poppy_close();
/// "generic", "poppy-loose" or "poppy-close"; InputError for another name.
RftCoefficients rft_medium(const std::string& name, double scale = 1.0);

/// Vertical stress per depth: α_z = A00 + A10 cos 2β + B11 sin(2β+γ) + B01 sin γ + B₋11 sin(−2β+γ).
double rft_alpha_z(const RftCoefficients& c, double beta, double gamma);
/// Horizontal stress per depth: α_x = C11 cos(2β+γ) + C01 cos γ + C₋11 cos(−2β+γ) + D10 sin 2β.
double rft_alpha_x(const RftCoefficients& c, double beta, double gamma);

}  // namespace undulate::mechanics
