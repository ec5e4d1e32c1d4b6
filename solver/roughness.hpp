// Rail roughness (formulation §7, docs/artifacts.md "railmodal.roughness"): a third-octave band spectrum of
// wavelength, the seeded synthesis of a periodic random profile on the cyclic length L, the third-octave
// analysis of any sampled periodic profile, and an optional wheel/rail contact filter.
//
// Bands are bands of wavenumber f = 1/λ (cycles/m) on the base-10 definition: band k has the centre
// f_c = 10^(k/10) and the edges f_c·10^(±1/20), so k = 4 is the "40 cm" band (λ_c = 39.8 cm) and k = 25 the
// "0.315 cm" band. Levels are L_r = 10·log10(r_rms² / r0²) dB re r0 = 1 µm.
//
// A profile of period L is the series r(x) = Σ_n A_n cos(2π n x / L + φ_n) over the harmonics n inside the
// target bands. Harmonic n (wavenumber n/L) belongs to band floor(10·log10(n/L) + 1/2): the bands are
// half-open [lower, upper) in wavenumber, so a harmonic exactly on an edge (which only rounding can give, the
// edges 10^((2k±1)/20) being irrational) is counted once, in the upper band. Synthesis and analysis use this
// one rule, so they agree on every harmonic and a re-analysis returns the target to round-off.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "solver/uniform_series.hpp"

namespace railmodal::solver {

inline constexpr const char* roughness_schema = "railmodal.roughness";
inline constexpr int roughness_schema_version = 1;
inline constexpr double roughness_reference = 1e-6;  // r0 (m) of the levels

// --- third-octave bands of wavenumber (cycles/m) ---
double band_centre(int band);      // 10^(k/10)
double band_lower_edge(int band);  // 10^((k − 1/2)/10)
double band_upper_edge(int band);  // 10^((k + 1/2)/10)
// The band holding wavenumber f > 0 (the half-open rule above).
int band_of_wavenumber(double cycles_per_metre);

// Target levels per band, ascending band (descending wavelength).
struct BandSpectrum {
  std::vector<int> bands;                  // k
  std::vector<double> nominal_wavelength;  // m, as the source tabulates it (40 cm, 31.5 cm, ...)
  std::vector<double> level;               // dB re 1 µm
};

// The ISO 3095:2013 (Figure 2) limit of rail roughness, 22 bands from 40 cm to 0.315 cm; the same curve is
// EN 15610:2009's listing of the 2007 TSI Noise limit (reference/DATA.md §5).
BandSpectrum iso3095_limit();
// A user spectrum: text lines "wavelength_m,level_dB" ('#' comments, blank lines and one header line are
// skipped); each wavelength must lie within a tenth of a band of a centre 10^(-k/10) m (so the preferred
// numbers 40, 31.5, ... cm all do), each band at most once. InputError naming file and line otherwise.
BandSpectrum read_band_spectrum(const std::filesystem::path& path);
// Every level raised by `offset_db`.
BandSpectrum with_level_offset(BandSpectrum spectrum, double offset_db);

// A periodic profile r(x) = Σ amplitude_i cos(2π harmonic_i x / length + phase_i), harmonics ascending.
struct RoughnessSeries {
  double length = 0;                   // L (m), the period
  Eigen::VectorXi harmonic;            // n ≥ 1: wavenumber n/L (cycles/m)
  Eigen::VectorXd amplitude;           // A_n (m), ≥ 0
  Eigen::VectorXd phase;               // φ_n (rad)
  Eigen::VectorXd wavenumber() const;  // 2π n / L (rad/m)
};

// Every harmonic n/L inside a target band, all with the band's amplitude A = sqrt(2 ms_k / count_k),
// ms_k = r0² 10^(L_k/10), so each band's mean square is its target exactly (a flat spectrum inside a band);
// phases 2π·u from std::mt19937_64(seed), u = (draw >> 11)·2⁻⁵³, one draw per harmonic in ascending order
// (bit-reproducible on every platform). InputError naming the length if a band holds no harmonic.
RoughnessSeries synthesise_roughness(const BandSpectrum& target, double length, std::uint64_t seed);

// r(x_j) at x_j = j·L/samples, j = 0 .. samples−1 (an inverse DFT). InputError if a harmonic reaches the
// Nyquist limit samples/2 (the sampling cannot carry it).
Eigen::VectorXd sample_roughness(const RoughnessSeries& series, Eigen::Index samples);

// Band mean squares of a sampled profile taken as one period of length L: from its DFT X_n, harmonic
// 0 < n < N/2 carries 2|X_n|²/N² (Parseval), summed per band by the half-open rule; the mean is ignored.
// No window: exact for a periodic profile, not EN 15610's procedure for a measured record.
struct BandAnalysis {
  std::vector<int> bands;
  Eigen::VectorXd mean_square;  // m²
  Eigen::VectorXd level;        // dB re 1 µm (−inf for an empty band)
  Eigen::VectorXi bins;         // harmonics counted in each band
};
// InputError if a band reaches past the Nyquist wavenumber N/(2L).
BandAnalysis third_octave_analysis(const Eigen::VectorXd& profile, double length,
                                   const std::vector<int>& bands);

// Contact filter: the roughness the wheel feels is the average of r over the contact patch weighted by the
// Hertz pressure, for roughness fully correlated across the patch width. On an elliptic Hertz patch of
// length 2a the load per unit length along x is ∝ 1 − x²/a², so the gain of a component of wavenumber k is
//     H(ka) = 3 (sin ka − ka cos ka) / (ka)³      (H(0) = 1, H(π) = 3/π², first zero at ka = 4.4934)
// (zero phase: the weight is even). `wavenumber` in rad/m, `patch_length` = 2a (m).
double contact_filter_gain(double wavenumber, double patch_length);
// Each component scaled by H(ka) (a negative gain turns its phase by π).
RoughnessSeries contact_filtered(RoughnessSeries series, double patch_length);

// The profile a roughness artifact stores (`profile/r`, one period of the cyclic length L, the `length`
// attribute), periodic with period L; errors name the file.
UniformSeries read_sampled_roughness(const std::filesystem::path& path);

}  // namespace railmodal::solver
