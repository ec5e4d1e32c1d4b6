// Rail roughness (solver/roughness.hpp, formulation §7): the ISO 3095 table, the third-octave re-analysis
// of a synthesised profile, seeds, the analyser on pure sinusoids, the sampling against the series summed
// directly, the contact filter, input errors, railmodal-roughness as a user runs it, and the uniform series
// the profile is read back into.
#include "solver/roughness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "tests/common/scratch_dir.hpp"
#include "tests/stages/tool_runner.hpp"

namespace railmodal::solver {
namespace {

constexpr double pi = std::numbers::pi;
// reference/DATA.md: L = 42 m, V = 300 km/h, Δt = 5e-6 s, so L / (V Δt) = 100800 samples.
constexpr double rail_length = 42.0;
constexpr Eigen::Index rail_samples = 100800;

// r(x) summed term by term, independent of the DFT.
double series_at(const RoughnessSeries& series, double x) {
  double r = 0;
  for (Eigen::Index i = 0; i < series.harmonic.size(); ++i)
    r += series.amplitude[i] * std::cos(2 * pi * series.harmonic[i] * x / series.length + series.phase[i]);
  return r;
}

// A · cos(2π n x / L + 0.3) at x_j = j L / N.
Eigen::VectorXd sinusoid(double amplitude, int harmonic, Eigen::Index samples) {
  Eigen::VectorXd r(samples);
  for (Eigen::Index j = 0; j < samples; ++j)
    r[j] =
        amplitude * std::cos(2 * pi * harmonic * static_cast<double>(j) / static_cast<double>(samples) + 0.3);
  return r;
}

TEST(RoughnessSpectrum, Iso3095LimitIsTheTwentyTwoBandsOfFigure2) {
  const BandSpectrum iso = iso3095_limit();
  ASSERT_EQ(iso.bands.size(), 22u);
  for (std::size_t b = 0; b < iso.bands.size(); ++b) EXPECT_EQ(iso.bands[b], 4 + static_cast<int>(b));
  EXPECT_DOUBLE_EQ(iso.nominal_wavelength.front(), 0.40);
  EXPECT_DOUBLE_EQ(iso.level.front(), 17.1);
  EXPECT_DOUBLE_EQ(iso.level[6], 4.9);  // 10 cm
  EXPECT_DOUBLE_EQ(iso.nominal_wavelength.back(), 0.00315);
  EXPECT_DOUBLE_EQ(iso.level.back(), -11.0);
}

TEST(RoughnessSpectrum, BandEdgesAreBaseTenThirdOctaves) {
  EXPECT_DOUBLE_EQ(band_centre(10), 10.0);  // the 10 cm band
  EXPECT_NEAR(band_upper_edge(10) / band_lower_edge(10), std::pow(10.0, 0.1), 1e-14);
  EXPECT_EQ(band_of_wavenumber(band_upper_edge(10) * (1 - 1e-12)), 10);
  EXPECT_EQ(band_of_wavenumber(band_upper_edge(10) * (1 + 1e-12)), 11);
}

TEST(RoughnessSynthesis, ThirdOctaveReanalysisReturnsTheTargetInEveryBand) {
  const BandSpectrum target = iso3095_limit();
  const RoughnessSeries series = synthesise_roughness(target, rail_length, 1);
  const BandAnalysis analysis =
      third_octave_analysis(sample_roughness(series, rail_samples), rail_length, target.bands);
  double worst = 0;
  for (std::size_t b = 0; b < target.bands.size(); ++b) {
    const double error = std::abs(analysis.level[static_cast<Eigen::Index>(b)] - target.level[b]);
    worst = std::max(worst, error);
    // The acceptance criterion.
    EXPECT_LT(error, 0.5) << "band " << target.bands[b];
    // The stronger claim: amplitudes are set, not drawn, and the analyser counts exactly the synthesis'
    // harmonics (one band rule), so the error is round-off of the DFT (~1e-13 dB) even in the 40 cm band,
    // which holds only 24 harmonics on 42 m.
    EXPECT_LT(error, 1e-9) << "band " << target.bands[b];
  }
  EXPECT_EQ(analysis.bins[0], 24);  // harmonics 95..118: 2.2387 ≤ n/42 < 2.8184
  RecordProperty("max_band_error_dB", std::to_string(worst));
}

TEST(RoughnessSynthesis, SameSeedGivesTheSameProfile) {
  const BandSpectrum target = iso3095_limit();
  const Eigen::VectorXd first = sample_roughness(synthesise_roughness(target, rail_length, 7), rail_samples);
  const Eigen::VectorXd again = sample_roughness(synthesise_roughness(target, rail_length, 7), rail_samples);
  EXPECT_EQ(first, again);  // bit for bit: the phases come from the engine's specified output
}

TEST(RoughnessSynthesis, AnotherSeedGivesAnotherProfileWithTheSameBandLevels) {
  const BandSpectrum target = iso3095_limit();
  const Eigen::VectorXd first = sample_roughness(synthesise_roughness(target, rail_length, 7), rail_samples);
  const Eigen::VectorXd other = sample_roughness(synthesise_roughness(target, rail_length, 8), rail_samples);
  // Independent phases: the difference has about √2 times the profile's rms, nowhere near zero.
  EXPECT_GT((first - other).norm(), 0.5 * first.norm());
  const BandAnalysis a = third_octave_analysis(first, rail_length, target.bands);
  const BandAnalysis b = third_octave_analysis(other, rail_length, target.bands);
  EXPECT_LT((a.level - b.level).cwiseAbs().maxCoeff(), 1e-9);  // both are the target to round-off
}

TEST(RoughnessSynthesis, SamplesAreTheSeriesSummedDirectly) {
  // A smooth length, 100800 = 2⁶3²5²7, and a prime one, 100003 (FFTW's own prime-size algorithm).
  const RoughnessSeries series = synthesise_roughness(iso3095_limit(), rail_length, 3);
  for (const Eigen::Index samples : {rail_samples, Eigen::Index{100003}}) {
    const Eigen::VectorXd r = sample_roughness(series, samples);
    const double dx = rail_length / static_cast<double>(samples);
    // The direct sum is the less exact side: its cosine arguments reach 2π·14 900 x/L rad (rounding ~1e-11
    // rad near x = L) over ~15 000 terms, measured differences up to 2e-18 m.
    for (const Eigen::Index j : {Eigen::Index{0}, Eigen::Index{1}, samples / 3, samples - 1})
      EXPECT_NEAR(r[j], series_at(series, static_cast<double>(j) * dx), 1e-17)
          << samples << " samples, j = " << j;
  }
}

TEST(RoughnessAnalysis, PureSinusoidLandsWithItsLevelInItsBand) {
  // 3 µm at 10 cm (harmonic 420 of 42 m) and at 4.2 cm (harmonic 1000, band 14: 1/0.042 = 23.8 1/m).
  const std::vector<int> bands = iso3095_limit().bands;
  for (const Eigen::Index samples : {rail_samples, Eigen::Index{100003}}) {
    for (const auto& [harmonic, band] : {std::pair{420, 10}, std::pair{1000, 14}}) {
      const BandAnalysis analysis =
          third_octave_analysis(sinusoid(3e-6, harmonic, samples), rail_length, bands);
      for (std::size_t b = 0; b < bands.size(); ++b) {
        const double level = analysis.level[static_cast<Eigen::Index>(b)];
        if (bands[b] == band)  // rms 3/√2 µm: 20 log10(3/√2) = 6.532 dB
          EXPECT_NEAR(level, 20 * std::log10(3 / std::sqrt(2.0)), 1e-9) << samples;
        else  // round-off leakage only, ~1e-16 of the amplitude
          EXPECT_LT(level, -150) << samples << " samples, band " << bands[b];
      }
    }
  }
}

TEST(ContactFilter, GainAtKnownPoints) {
  const double patch = 0.012, a = patch / 2;
  // ka = π (wavelength = patch length): H = 3/π².
  EXPECT_NEAR(contact_filter_gain(pi / a, patch), 3 / (pi * pi), 1e-15);
  // ka = 1: 3 (sin 1 − cos 1).
  EXPECT_NEAR(contact_filter_gain(1 / a, patch), 0.9035060368192702, 1e-15);
  // First zero at tan(ka) = ka.
  EXPECT_NEAR(contact_filter_gain(4.493409457909064 / a, patch), 0.0, 1e-15);
  // The series below ka = 0.1 meets the closed form: 1e-13 is the closed form's cancellation error there.
  EXPECT_NEAR(contact_filter_gain(0.1 * (1 - 1e-12) / a, patch), contact_filter_gain(0.1 / a, patch), 1e-13);
  EXPECT_DOUBLE_EQ(contact_filter_gain(0.0, patch), 1.0);
}

TEST(ContactFilter, ScalesEachComponentAndTurnsNegativeGainsIntoPhase) {
  RoughnessSeries series;
  series.length = 1.0;
  series.harmonic = Eigen::Vector2i(10, 100);
  series.amplitude = Eigen::Vector2d(1e-6, 1e-6);
  series.phase = Eigen::Vector2d(0.1, 0.2);
  // 2a = 1 cm: ka = 0.314 (H ≈ 0.99) and 3.14 (H = 3/π²); then 2a = 2 cm: ka = 6.28, H = −3/(2π)² < 0.
  const RoughnessSeries filtered = contact_filtered(series, 0.01);
  EXPECT_NEAR(filtered.amplitude[1], 1e-6 * 3 / (pi * pi), 1e-21);
  EXPECT_DOUBLE_EQ(filtered.phase[1], 0.2);
  const RoughnessSeries turned = contact_filtered(series, 0.02);
  EXPECT_NEAR(turned.amplitude[1], 1e-6 * 3 / (4 * pi * pi), 1e-21);
  EXPECT_DOUBLE_EQ(turned.phase[1], 0.2 + pi);
  // The filtered profile is the contact-averaged one: r_f = Σ H A cos(...), checked at x = 0.
  const double expected = contact_filter_gain(2 * pi * 10, 0.02) * 1e-6 * std::cos(0.1) +
                          contact_filter_gain(2 * pi * 100, 0.02) * 1e-6 * std::cos(0.2);
  EXPECT_NEAR(sample_roughness(turned, 1000)[0], expected, 1e-20);
}

TEST(RoughnessErrors, ShortLengthCoarseSamplingAndBandsPastNyquist) {
  // On 1 m no harmonic n/1 lies in the 40 cm band [2.239, 2.818) 1/m.
  EXPECT_THROW(synthesise_roughness(iso3095_limit(), 1.0, 1), InputError);
  const RoughnessSeries series = synthesise_roughness(iso3095_limit(), rail_length, 1);
  // The 0.315 cm band reaches harmonic 14 900: 20 000 samples cannot carry it.
  EXPECT_THROW(sample_roughness(series, 20000), InputError);
  EXPECT_THROW(third_octave_analysis(Eigen::VectorXd::Zero(20000), rail_length, {25}), InputError);
}

class RoughnessFiles : public testing::ScratchDirTest {};

TEST_F(RoughnessFiles, ReadsAUserSpectrum) {
  write_text(file("s.csv"), "# measured\nwavelength_m,level_dB\n0.08, 2.5\n\n0.4,10\n0.0315,-1\n");
  const BandSpectrum spectrum = read_band_spectrum(file("s.csv"));
  EXPECT_EQ(spectrum.bands, (std::vector<int>{4, 11, 15}));  // sorted by band
  EXPECT_EQ(spectrum.level, (std::vector<double>{10, 2.5, -1}));
  EXPECT_EQ(with_level_offset(spectrum, -2).level, (std::vector<double>{8, 0.5, -3}));
}

TEST_F(RoughnessFiles, RejectsWavelengthsOffTheBandsAndRepeatedBands) {
  write_text(file("off.csv"), "0.4,10\n0.45,9\n");  // 0.45 m is half-way between bands 3 and 4
  write_text(file("twice.csv"), "0.4,10\n0.398,9\n");
  write_text(file("junk.csv"), "wavelength,level\n0.4,ten\n");
  for (const char* name : {"off.csv", "twice.csv", "junk.csv"}) {
    try {
      read_band_spectrum(file(name));
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(std::string(name) + "' line 2"), std::string::npos)
          << error.what();
    }
  }
}

// railmodal-roughness as a user runs it.
class RoughnessToolTest : public testing::ScratchDirTest {
 protected:
  testing::ToolRun run(const std::string& options) {
    return testing::run_command(testing::tool("railmodal-roughness") + " --quiet " + options,
                                file("stderr.txt"));
  }
};

TEST_F(RoughnessToolTest, WritesTheProfileAndTheBandTable) {
  const testing::ToolRun result = run(
      "--speed 83.333333333333 --time-step 5e-6 --seed 5 --contact-filter 0.011 -o " + file("r.h5").string());
  ASSERT_EQ(result.status, 0) << result.errors;
  io::ArtifactReader reader(file("r.h5"), roughness_schema, 1, 1);
  EXPECT_EQ(reader.read_vector("profile/r").size(), rail_samples);
  EXPECT_EQ(reader.numeric_attribute("", "samples").value(), rail_samples);
  EXPECT_EQ(reader.numeric_attribute("", "seed").value(), 5);
  EXPECT_LT(reader.numeric_attribute("", "max_band_error").value(), 1e-9);  // round-off, as above
  // A band level is -inf where its mean square is 0, so the band table is read as stored.
  const Eigen::VectorXd attenuation =
      reader.read_vector("bands/contact_filter_attenuation", 22, io::NonFinite::allow);
  // 2a = 11 mm: 40 cm band ka ≈ 0.09, H² ≈ 0.9985 (−0.007 dB); 0.315 cm band ka ≈ 11, far past the first
  // zero.
  EXPECT_NEAR(attenuation[0], 0.0, 0.01);
  EXPECT_LT(attenuation[21], -20.0);
}

TEST_F(RoughnessToolTest, BadInputExitsWithStatusTwoNamingTheOption) {
  const std::string out = " -o " + file("r.h5").string();
  const std::pair<std::string, std::string> cases[] = {
      {"--dx 0.002" + out, "--dx"},                 // Nyquist 250 1/m, below the 0.315 cm band
      {"--length 1 --dx 1e-4" + out, "--length"},   // no harmonic in the 40 cm band
      {"--length -3 --dx 1e-4" + out, "--length"},  // not positive
      {out, "--dx"},                                // no sampling given
      {"--dx 1e-4 --spectrum " + file("none.csv").string() + out, "none.csv"},
  };
  for (const auto& [options, named] : cases) {
    const testing::ToolRun result = run(options);
    EXPECT_EQ(result.status, 2) << options << ": " << result.errors;
    EXPECT_NE(result.errors.find(named), std::string::npos) << result.errors;
    EXPECT_FALSE(std::filesystem::exists(file("r.h5"))) << options;
  }
}

// The series both the roughness and the contact force are read into: exact at the samples, linear
// between them (the interpolant of a line is the line itself to round-off), periodic or clamped beyond.
TEST(UniformSeries, InterpolatesLinearlyAndWrapsOrClamps) {
  const Eigen::VectorXd line = Eigen::VectorXd::LinSpaced(11, 1.0, 3.0);  // y = 1 + 2x on [0, 1]
  const UniformSeries periodic(line, 0.1, UniformSeries::Ends::periodic, "test");
  const UniformSeries clamped(line, 0.1, UniformSeries::Ends::clamped, "test");
  for (const double x : {0.0, 0.05, 0.3, 0.37, 0.99, 1.0})
    EXPECT_NEAR(clamped.at(x), 1.0 + 2.0 * x, 1e-14) << x;
  EXPECT_DOUBLE_EQ(clamped.at(-0.5), 1.0);
  EXPECT_DOUBLE_EQ(clamped.at(7.0), 3.0);
  EXPECT_DOUBLE_EQ(clamped.end(), 1.0);
  // Period 11 samples x 0.1 = 1.1: x = 1.05 lies between the last sample (3) and the first (1) again.
  EXPECT_NEAR(periodic.at(1.05), 2.0, 1e-14);
  EXPECT_NEAR(periodic.at(0.37 + 1.1), periodic.at(0.37), 1e-14);
  EXPECT_NEAR(periodic.at(0.37 - 3 * 1.1), periodic.at(0.37), 1e-14);
  EXPECT_DOUBLE_EQ(periodic.at(0.3), line(3));
  try {
    UniformSeries(Eigen::VectorXd::Ones(1), 0.1, UniformSeries::Ends::clamped, "file.h5: 'force/normal'");
    FAIL() << "one sample accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("file.h5: 'force/normal'"), std::string::npos) << error.what();
  }
  EXPECT_THROW(UniformSeries(line, 0.0, UniformSeries::Ends::periodic, "test"), InputError);
}

}  // namespace
}  // namespace railmodal::solver
