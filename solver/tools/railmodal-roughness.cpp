//               railmodal-roughness: a random rail roughness profile on the cyclic length
//
// Sample runs:
//   railmodal-roughness --length 42 --speed 83.333333333333 --time-step 5e-6 --seed 1 -o rail.roughness.h5
//   railmodal-roughness --length 42 --dx 1e-3 --level-offset -5 --contact-filter 0.011 -o smooth.roughness.h5
//   railmodal-roughness --length 42 --dx 5e-4 --spectrum measured.csv --seed 7 -o measured.roughness.h5
//
// Description: formulation §7. A periodic profile r(x) of period L (the cyclic rail) is synthesised as a sum
// of cosines at the harmonics n/L inside each third-octave band of a target spectrum (ISO 3095:2013's limit,
// or a CSV of wavelength,level), each band's amplitudes set so that its rms is the target exactly, the phases
// drawn from std::mt19937_64(seed). The profile is sampled at x_j = j·Δx with Δx = L/N, N = round(L/Δx) and
// Δx = --dx or V·Δt (then r(V t_i) is sample i mod N). A third-octave re-analysis of the sampled profile
// checks the band levels; an optional contact filter (the Hertz-pressure average over a patch of length 2a)
// shapes the profile the contact sees. Writes railmodal.roughness (docs/artifacts.md).
#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/option_checks.hpp"
#include "common/resources.hpp"
#include "common/stage_tool.hpp"
#include "solver/roughness.hpp"

using namespace railmodal;

namespace {

// The profile's samples L/Δx and harmonics (about L times the top band's upper edge) in memory, before
// anything is synthesised: per sample the profile, the unfiltered copy and the complex FFT buffers of
// synthesis and re-analysis (~80 B), per harmonic its number, amplitude, phase and wavenumber (~40 B).
void require_feasible_sampling(double length, double dx, const solver::BandSpectrum& target,
                               const std::string& options) {
  const double samples = length / dx;
  const int top_band = target.bands.empty() ? 0 : *std::max_element(target.bands.begin(), target.bands.end());
  const double harmonics = length * solver::band_centre(top_band) * std::pow(10.0, 0.05);
  const double bytes = 80.0 * samples + 40.0 * harmonics, memory = usable_memory_bytes();
  if (bytes <= memory) return;
  throw InputError(log::cat(options, ": the profile would have ", format_count(samples), " samples and ",
                            format_count(harmonics), " harmonics, ", format_bytes(bytes),
                            " of memory (this machine's ", format_bytes(memory),
                            "); raise the spacing or shorten --length"));
}

}  // namespace

int main(int argc, char** argv) {
  StageTool tool("roughness",
                 "Random rail roughness profile on the cyclic length, from a third-octave spectrum.");

  // 1. Options: the length and sampling, the spectrum and its offset, the seed, the contact filter. The
  //    options without a default are recorded as null in `parameters` when not given.
  double length = 42.0, dx = 0, speed = 0, time_step = 0, level_offset = 0, patch_length = 0;
  std::int64_t seed = 1;
  std::string spectrum_name = "iso3095", output_file;
  auto& app = tool.app();
  app.add_option("-L,--length", length, "cyclic length L (m): the profile's period")
      ->check(checks::positive());
  auto* dx_option = app.add_option("--dx", dx, "sample spacing (m); or give --speed and --time-step")
                        ->default_str("")
                        ->check(checks::positive());
  auto* speed_option = app.add_option("-V,--speed", speed, "vehicle speed V (m/s): spacing V·Δt")
                           ->default_str("")
                           ->check(checks::positive());
  auto* step_option = app.add_option("--time-step", time_step, "time step Δt (s): spacing V·Δt")
                          ->default_str("")
                          ->check(checks::positive());
  app.add_option("--spectrum", spectrum_name, "iso3095, or a CSV file of wavelength_m,level_dB lines");
  app.add_option("--level-offset", level_offset, "added to every band level (dB)")->check(checks::finite());
  app.add_option("--seed", seed, "seed of the random phases (std::mt19937_64), 0 .. 2^63 - 1")
      ->check(checks::non_negative_integer());
  auto* filter_option = app.add_option("--contact-filter", patch_length,
                                       "apply the contact filter of a patch of this length 2a (m)")
                            ->default_str("")
                            ->check(checks::positive());
  app.add_option("-o,--out", output_file, "roughness artifact to write (railmodal.roughness)")->required();
  dx_option->excludes(speed_option)->excludes(step_option);
  speed_option->needs(step_option);
  step_option->needs(speed_option);

  return tool.run(argc, argv, [&] {
    io::check_destination(output_file, tool.overwrite());

    // 2. The target spectrum: ISO 3095's limit or the user's table, raised by the offset.
    const bool from_file = spectrum_name != "iso3095";
    const solver::BandSpectrum target = solver::with_level_offset(
        from_file ? solver::read_band_spectrum(spectrum_name) : solver::iso3095_limit(), level_offset);

    // 3. The sampling grid on the cyclic length: N samples, Δx = L/N.
    if (dx_option->count() == 0 && speed_option->count() == 0)
      throw InputError("give the sample spacing: --dx, or --speed and --time-step");
    const double requested_dx = dx_option->count() ? dx : speed * time_step;
    require_feasible_sampling(length, requested_dx, target,
                              dx_option->count() ? "--length / --dx" : "--length / (--speed × --time-step)");
    const auto samples = static_cast<Eigen::Index>(std::llround(length / requested_dx));
    if (samples < 2)
      throw InputError(log::cat("--dx ", requested_dx, " m: not below the length ", length, " m"));
    const double spacing = length / static_cast<double>(samples);
    if (std::abs(spacing - requested_dx) > 1e-9 * requested_dx)
      log::warn("spacing ", requested_dx, " m does not divide the length ", length, " m: using ", spacing,
                " m (", samples, " samples)");

    // 4. Synthesis: every harmonic n/L inside the target bands, random phases from the seed.
    tool.step("synthesising the profile");
    solver::RoughnessSeries series;
    try {
      series = solver::synthesise_roughness(target, length, static_cast<std::uint64_t>(seed));
    } catch (const InputError& error) {
      throw InputError(std::string("--length: ") + error.what());
    }
    const int top_harmonic = series.harmonic.maxCoeff();
    if (2 * static_cast<Eigen::Index>(top_harmonic) >= samples)
      throw InputError(log::cat(dx_option->count() ? "--dx " : "--speed × --time-step ", spacing,
                                " m: too coarse for the shortest band (wavenumber ", top_harmonic / length,
                                " 1/m needs a spacing below ", 0.5 * length / top_harmonic, " m)"));
    const Eigen::VectorXd unfiltered = solver::sample_roughness(series, samples);

    // 5. Check: the third-octave re-analysis of the sampled profile against the target.
    const solver::BandAnalysis achieved = solver::third_octave_analysis(unfiltered, length, target.bands);
    const Eigen::VectorXd target_level = Eigen::Map<const Eigen::VectorXd>(
        target.level.data(), static_cast<Eigen::Index>(target.level.size()));
    const double max_band_error = (achieved.level - target_level).cwiseAbs().maxCoeff();

    // 6. Optional contact filter: the profile the contact sees, and the attenuation it gives each band.
    const bool filtered = filter_option->count() > 0;
    if (filtered) series = solver::contact_filtered(series, patch_length);
    const Eigen::VectorXd profile = filtered ? solver::sample_roughness(series, samples) : unfiltered;

    // 7. Write the artifact: the profile and its components, the band table, every option in `parameters`.
    tool.step("writing " + output_file);
    auto out = tool.create_artifact(
        output_file, solver::roughness_schema, solver::roughness_schema_version,
        from_file ? std::vector<std::filesystem::path>{spectrum_name} : std::vector<std::filesystem::path>{});
    const std::string db = "dB re 1e-6 m";
    out.write("profile/r", profile, "m");
    out.write("components/harmonic", series.harmonic, "1");
    out.write("components/wavenumber", series.wavenumber(), "rad/m");
    out.write("components/amplitude", series.amplitude, "m");
    out.write("components/phase", series.phase, "rad");
    out.write("bands/index", Eigen::Map<const Eigen::VectorXi>(target.bands.data(), target_level.size()),
              "1");
    Eigen::VectorXd centre_wavelength(target_level.size());
    for (Eigen::Index b = 0; b < centre_wavelength.size(); ++b)
      centre_wavelength[b] = 1.0 / solver::band_centre(target.bands[static_cast<std::size_t>(b)]);
    out.write("bands/centre_wavelength", centre_wavelength, "m");
    out.write("bands/nominal_wavelength",
              Eigen::Map<const Eigen::VectorXd>(target.nominal_wavelength.data(), target_level.size()), "m");
    out.write("bands/target_level", target_level, db);
    out.write("bands/achieved_level", achieved.level, db);
    out.write("bands/harmonics", achieved.bins, "1");
    if (filtered) {
      const solver::BandAnalysis seen = solver::third_octave_analysis(profile, length, target.bands);
      out.write("bands/filtered_level", seen.level, db);
      out.write("bands/contact_filter_attenuation", seen.level - achieved.level, "dB");
    }
    out.set_attribute("", "length", length);
    out.set_attribute("", "dx", spacing);
    out.set_attribute("", "samples", static_cast<long long>(samples));
    out.set_attribute("", "seed", static_cast<long long>(seed));
    out.set_attribute("", "contact_filter_patch_length", filtered ? patch_length : 0.0);
    out.set_attribute("", "max_band_error", max_band_error);
    out.commit();
    log::info("wrote ", output_file, ": ", samples, " samples at ", spacing, " m, ", series.harmonic.size(),
              " harmonics in ", target.bands.size(), " bands, max band error ", max_band_error, " dB",
              filtered ? log::cat(", contact filter 2a = ", patch_length, " m") : "");
  });
}
