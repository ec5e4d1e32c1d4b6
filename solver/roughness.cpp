// Rail roughness: spectrum tables, seeded synthesis, third-octave analysis, contact filter (roughness.hpp).
#include "solver/roughness.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <utility>

// The FFTW backend of Eigen's FFT (this is the only user of Eigen's FFT: no other definition exists).
#define EIGEN_FFTW_DEFAULT
#include <unsupported/Eigen/FFT>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::solver {
namespace {

using Complex = std::complex<double>;
using ComplexVector = std::vector<Complex>;

// DFT of any length in O(N log N), N = L/Δx set by the user (primes included): Eigen's FFT on its FFTW
// backend (Eigen's default kissfft costs O(N p) for a prime factor p: 70 s for N = 100 801).
ComplexVector dft(const ComplexVector& x) {
  Eigen::FFT<double> fft;
  ComplexVector result;
  fft.fwd(result, x);
  return result;
}

// Phase 2π u with u uniform on [0, 1) from the top 53 bits of one draw: the standard fixes mt19937_64's
// output, unlike uniform_real_distribution's, so a seed gives the same profile everywhere.
double random_phase(std::mt19937_64& engine) {
  return 2.0 * std::numbers::pi * static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

// Harmonics n (wavenumber n/L) of `band`: those with band_of_wavenumber(n/L) == band.
std::vector<int> harmonics_of_band(int band, double length) {
  std::vector<int> harmonics;
  const auto first = static_cast<long>(std::floor(band_lower_edge(band) * length)) - 1;
  const auto last = static_cast<long>(std::ceil(band_upper_edge(band) * length)) + 1;
  for (long n = std::max(first, 1L); n <= last; ++n)
    if (band_of_wavenumber(static_cast<double>(n) / length) == band) harmonics.push_back(static_cast<int>(n));
  return harmonics;
}

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1);
}

// Parses "a,b" as two finite numbers; false if the line is not of that form.
bool parse_pair(const std::string& line, double& first, double& second) {
  const auto comma = line.find(',');
  if (comma == std::string::npos) return false;
  const std::string left = trim(line.substr(0, comma)), right = trim(line.substr(comma + 1));
  if (left.empty() || right.empty()) return false;
  char* end = nullptr;
  first = std::strtod(left.c_str(), &end);
  if (*end != '\0') return false;
  second = std::strtod(right.c_str(), &end);
  return *end == '\0' && std::isfinite(first) && std::isfinite(second);
}

double level_of_mean_square(double mean_square) {
  return 10.0 * std::log10(mean_square / (roughness_reference * roughness_reference));
}

double mean_square_of_level(double level) {
  return roughness_reference * roughness_reference * std::pow(10.0, level / 10.0);
}

}  // namespace

double band_centre(int band) {
  return std::pow(10.0, band / 10.0);
}
double band_lower_edge(int band) {
  return std::pow(10.0, (band - 0.5) / 10.0);
}
double band_upper_edge(int band) {
  return std::pow(10.0, (band + 0.5) / 10.0);
}

int band_of_wavenumber(double cycles_per_metre) {
  return static_cast<int>(std::floor(10.0 * std::log10(cycles_per_metre) + 0.5));
}

BandSpectrum iso3095_limit() {
  // ISO 3095:2013 Figure 2 (reference/DATA.md §5): nominal wavelength (cm) and level (dB re 1 µm).
  static constexpr double wavelength_cm[] = {40,   31.5, 25,  20,  16,   12.5, 10,  8,    6.3, 5,   4,
                                             3.15, 2.5,  2.0, 1.6, 1.25, 1.0,  0.8, 0.63, 0.5, 0.4, 0.315};
  static constexpr double level_db[] = {17.1, 15.0, 13.0, 11.0, 9.0,  7.0,  4.9,  2.9,  0.9,  -1.1,  -3.2,
                                        -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0};
  BandSpectrum spectrum;
  for (std::size_t i = 0; i < std::size(level_db); ++i) {
    spectrum.bands.push_back(band_of_wavenumber(100.0 / wavelength_cm[i]));
    spectrum.nominal_wavelength.push_back(wavelength_cm[i] / 100.0);
    spectrum.level.push_back(level_db[i]);
  }
  return spectrum;
}

BandSpectrum read_band_spectrum(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("spectrum file '" + path.string() + "': cannot be read");
  const auto where = [&](int line) {
    return "spectrum file '" + path.string() + "' line " + std::to_string(line);
  };
  std::vector<std::tuple<int, double, double>> rows;  // band, nominal wavelength, level
  std::set<int> seen;
  std::string line;
  bool header_allowed = true;
  for (int number = 1; std::getline(in, line); ++number) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    double wavelength = 0, level = 0;
    if (!parse_pair(line, wavelength, level)) {
      if (std::exchange(header_allowed, false)) continue;  // one header line, e.g. "wavelength_m,level_dB"
      throw InputError(where(number) + ": expected 'wavelength_m,level_dB', found '" + line + "'");
    }
    header_allowed = false;
    if (wavelength <= 0) throw InputError(where(number) + ": the wavelength must be positive");
    const double exact_band = -10.0 * std::log10(wavelength);
    const int band = static_cast<int>(std::lround(exact_band));
    // A tenth of a band (2.3 %): the preferred numbers lie within 0.042 of their band, neighbours 1 apart.
    if (std::abs(exact_band - band) > 0.1)
      throw InputError(log::cat(where(number), ": wavelength ", wavelength,
                                " m is not a third-octave band centre 10^(-k/10) m (nearest ",
                                std::pow(10.0, -band / 10.0), " m)"));
    if (!seen.insert(band).second)
      throw InputError(log::cat(where(number), ": a second level for the band of ", wavelength, " m"));
    rows.emplace_back(band, wavelength, level);
  }
  if (rows.empty()) throw InputError("spectrum file '" + path.string() + "': no bands");
  std::sort(rows.begin(), rows.end());
  BandSpectrum spectrum;
  for (const auto& [band, wavelength, level] : rows) {
    spectrum.bands.push_back(band);
    spectrum.nominal_wavelength.push_back(wavelength);
    spectrum.level.push_back(level);
  }
  return spectrum;
}

BandSpectrum with_level_offset(BandSpectrum spectrum, double offset_db) {
  for (double& level : spectrum.level) level += offset_db;
  return spectrum;
}

Eigen::VectorXd RoughnessSeries::wavenumber() const {
  return (2.0 * std::numbers::pi / length) * harmonic.cast<double>();
}

RoughnessSeries synthesise_roughness(const BandSpectrum& target, double length, std::uint64_t seed) {
  if (!(length > 0)) throw InputError(log::cat("roughness length ", length, " m: must be positive"));
  if (std::adjacent_find(target.bands.begin(), target.bands.end(), std::greater_equal<>()) !=
      target.bands.end())
    throw InputError("roughness target: bands must be distinct and ascending");
  std::vector<int> harmonics;
  std::vector<double> amplitudes;
  for (std::size_t b = 0; b < target.bands.size(); ++b) {
    const std::vector<int> band_harmonics = harmonics_of_band(target.bands[b], length);
    if (band_harmonics.empty())
      throw InputError(log::cat("roughness length ", length, " m: the band of ", target.nominal_wavelength[b],
                                " m holds no harmonic n/L; a longer length is needed"));
    // Σ A²/2 over the band's harmonics = ms: the band's rms is its target exactly.
    const double amplitude =
        std::sqrt(2.0 * mean_square_of_level(target.level[b]) / static_cast<double>(band_harmonics.size()));
    harmonics.insert(harmonics.end(), band_harmonics.begin(), band_harmonics.end());
    amplitudes.insert(amplitudes.end(), band_harmonics.size(), amplitude);
  }
  RoughnessSeries series;
  series.length = length;
  series.harmonic =
      Eigen::Map<const Eigen::VectorXi>(harmonics.data(), static_cast<Eigen::Index>(harmonics.size()));
  series.amplitude =
      Eigen::Map<const Eigen::VectorXd>(amplitudes.data(), static_cast<Eigen::Index>(amplitudes.size()));
  series.phase.resize(series.harmonic.size());
  std::mt19937_64 engine(seed);
  for (double& phase : series.phase) phase = random_phase(engine);
  return series;
}

Eigen::VectorXd sample_roughness(const RoughnessSeries& series, Eigen::Index samples) {
  if (series.harmonic.size() > 0 && 2 * static_cast<Eigen::Index>(series.harmonic.maxCoeff()) >= samples)
    throw InputError(log::cat("roughness sampling: ", samples, " samples on ", series.length,
                              " m cannot carry the wavenumber ", series.harmonic.maxCoeff() / series.length,
                              " 1/m (Nyquist ", 0.5 * static_cast<double>(samples) / series.length,
                              " 1/m); a finer spacing is needed"));
  // r_j = Re Σ_n c_n e^{+2πi nj/N} with c_n = A_n e^{iφ_n}, which is Re DFT(conj c)_j.
  ComplexVector coefficients(static_cast<std::size_t>(samples), 0.0);
  for (Eigen::Index i = 0; i < series.harmonic.size(); ++i)
    coefficients[static_cast<std::size_t>(series.harmonic[i])] +=
        std::polar(series.amplitude[i], -series.phase[i]);
  const ComplexVector transform = dft(coefficients);
  Eigen::VectorXd profile(samples);
  for (Eigen::Index j = 0; j < samples; ++j) profile[j] = transform[static_cast<std::size_t>(j)].real();
  return profile;
}

BandAnalysis third_octave_analysis(const Eigen::VectorXd& profile, double length,
                                   const std::vector<int>& bands) {
  const Eigen::Index n = profile.size();
  const double nyquist = 0.5 * static_cast<double>(n) / length;
  for (int band : bands)
    if (band_upper_edge(band) > nyquist)
      throw InputError(log::cat("third-octave analysis: the band centred on ", 1.0 / band_centre(band),
                                " m reaches past the Nyquist wavenumber ", nyquist, " 1/m of ", n,
                                " samples on ", length, " m"));
  BandAnalysis analysis;
  analysis.bands = bands;
  analysis.mean_square = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(bands.size()));
  analysis.bins = Eigen::VectorXi::Zero(static_cast<Eigen::Index>(bands.size()));
  if (!bands.empty()) {
    const ComplexVector transform = dft(ComplexVector(profile.data(), profile.data() + n));
    const double scale = 1.0 / (static_cast<double>(n) * static_cast<double>(n));
    // Every band lies below the Nyquist wavenumber (checked above), so each harmonic h < N/2 has its mirror
    // image N − h: together 2|X_h|²/N².
    for (Eigen::Index h = 1; 2 * h < n; ++h) {
      const int band = band_of_wavenumber(static_cast<double>(h) / length);
      const auto slot = std::find(bands.begin(), bands.end(), band);
      if (slot == bands.end()) continue;
      const auto b = slot - bands.begin();
      analysis.mean_square[b] += 2.0 * std::norm(transform[static_cast<std::size_t>(h)]) * scale;
      ++analysis.bins[b];
    }
  }
  analysis.level = analysis.mean_square.unaryExpr(
      [](double ms) { return ms > 0 ? level_of_mean_square(ms) : -std::numeric_limits<double>::infinity(); });
  return analysis;
}

double contact_filter_gain(double wavenumber, double patch_length) {
  const double u = std::abs(wavenumber) * 0.5 * patch_length;  // ka
  // Below ka = 0.1 the closed form loses digits to cancellation; its Taylor series to u⁶ is exact to 1e-14.
  if (u < 0.1) return 1.0 - u * u / 10.0 + std::pow(u, 4) / 280.0 - std::pow(u, 6) / 15120.0;
  return 3.0 * (std::sin(u) - u * std::cos(u)) / (u * u * u);
}

RoughnessSeries contact_filtered(RoughnessSeries series, double patch_length) {
  if (!(patch_length > 0))
    throw InputError(log::cat("contact filter: patch length ", patch_length, " m must be positive"));
  const Eigen::VectorXd k = series.wavenumber();
  for (Eigen::Index i = 0; i < k.size(); ++i) {
    const double gain = contact_filter_gain(k[i], patch_length);
    series.amplitude[i] *= std::abs(gain);
    if (gain < 0) series.phase[i] += std::numbers::pi;
  }
  return series;
}

UniformSeries read_sampled_roughness(const std::filesystem::path& path) {
  const io::ArtifactReader reader(path, roughness_schema, roughness_schema_version, roughness_schema_version);
  const auto length = reader.numeric_attribute("", "length");
  if (!length) throw InputError(path.string() + ": roughness artifact without the root attribute 'length'");
  Eigen::VectorXd samples = reader.read_vector("profile/r");
  const double spacing = *length / static_cast<double>(std::max<Eigen::Index>(samples.size(), 1));
  return UniformSeries(std::move(samples), spacing, UniformSeries::Ends::periodic,
                       path.string() + ": roughness profile 'profile/r'");
}

}  // namespace railmodal::solver
