// Lines in a residual's power spectrum, judged against a background that follows the spectrum's
// own shape (a red-noise background for a random walk), and named as aliases of revolution
// harmonics where they are one.
#pragma once

#include <cstddef>
#include <vector>

namespace rwtacho::analysis {

struct SpectralLine {
  double cyclesPerSample = 0.0;
  double hz = 0.0;
  double perRevolution = 0.0;    ///< frequency / rotation frequency
  double power = 0.0;            ///< relative to the mean power of the residual spectrum
  double aboveBackground = 0.0;  ///< power / the background's power at this frequency
  double falseAlarm = 1.0;       ///< chance that noise alone gives a peak this high anywhere in the spectrum
  int harmonic = 0;              ///< h > 0: the line is h x the revolution frequency (0: none found)
  bool aliased = false;          ///< that harmonic lies above the Nyquist frequency: sampling folded it here
};

/// The background of a periodogram p[0..M/2]: the running median over a window whose width grows
/// with the frequency (k/2 .. 3k/2, at least 16 bins), divided by ln 2 (the median of an exponential
/// periodogram ordinate is ln 2 times its mean). A smooth spectrum of any shape (white, 1/f^2 of a
/// random walk) is its own background; a line stands out of it.
std::vector<double> spectrumBackground(const std::vector<double>& p);

/// The peaks of p that stand out of the background with a false-alarm probability below
/// maxFalseAlarm over the whole spectrum (periodogram ordinates of noise are exponential about
/// the background: P(ratio > x) = exp(-x), times the number of independent bins), strongest
/// first, at most maxLines. revPerSample names the revolution harmonic each line is (directly or
/// folded by the sampling) when it lies within two bins of one (harmonics 1 .. maxHarmonic).
/// meanPower normalises SpectralLine::power.
std::vector<SpectralLine> findSpectralLines(const std::vector<double>& p, std::size_t paddedLength, std::size_t samples,
                                            double tsSec, double revPerSample, const std::vector<double>& background,
                                            std::size_t maxLines, double maxFalseAlarm, int maxHarmonic);

/// The harmonic h (1 .. maxHarmonic) of revPerSample whose folded frequency lies within tol
/// cycles/sample of f, or 0; aliased tells whether h x revPerSample lies above 0.5 cycles/sample.
int revolutionHarmonic(double f, double revPerSample, double tol, int maxHarmonic, bool& aliased);

}  // namespace rwtacho::analysis
