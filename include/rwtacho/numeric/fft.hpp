// Power spectrum of a real sequence (radix-2 FFT, zero-padded), for the residual spectrum.
#pragma once

#include <vector>

namespace rwtacho::numeric {

/// |X_k|^2 / N for k = 0..M/2 of the zero-padded length-M (power of two >= x.size()) transform,
/// after removing the mean. Frequency of bin k: k / M cycles per sample.
std::vector<double> powerSpectrum(const std::vector<double>& x, std::size_t& paddedLength);

}  // namespace rwtacho::numeric
