#include "app/mohr_coulomb_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "lab/mohr_coulomb.hpp"
#include "lab/plots.hpp"

namespace micpdem {

namespace {

constexpr double kDegree = M_PI / 180.0;

// Mohr circles of the peaks (centre (s1 + s3)/2, radius (s1 - s3)/2) and the envelope
// tau = c + sigma tan(phi), in kPa.
PlotScript mohr_circle_plot(const std::vector<TriaxialPeak>& tests, const MohrCoulombFit& fit,
                            const std::string& stem) {
  std::string s3 = "array sigma3[" + std::to_string(tests.size()) + "] = [";
  std::string s1 = "array sigma1[" + std::to_string(tests.size()) + "] = [";
  double largest = 0;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    s3 += fmt::format("{}{}", i ? ", " : "", tests[i].confining_pressure / 1000);
    s1 += fmt::format("{}{}", i ? ", " : "", tests[i].major_principal_stress() / 1000);
    largest = std::max(largest, tests[i].major_principal_stress() / 1000);
  }
  PlotScript p;
  p.stem = stem;
  p.description = "Mohr circles at the peak of each triaxial test and the Mohr-Coulomb envelope";
  p.setup = s3 + "]  # confining pressure [kPa]\n" + s1 + "]  # sigma_3 + peak deviator [kPa]\n" +
            fmt::format("cohesion = {}  # kPa\nfriction_angle = {}  # degrees\nsigma_max = {}\n",
                        fit.cohesion / 1000, fit.friction_angle / kDegree, largest * 1.05);
  p.body = fmt::format(
               "set title {}\n",
               gnuplot_string(fmt::format(
                   "Mohr-Coulomb: c = {:.4g} kPa, phi = {:.2f} deg ({} tests, R^2 = {:.4f})",
                   fit.cohesion / 1000, fit.friction_angle / kDegree, fit.tests, fit.r_squared))) +
           "set xlabel 'normal stress [kPa]'\n"
           "set ylabel 'shear stress [kPa]'\n"
           "set size ratio -1\n"
           "set grid\n"
           "set key top left\n"
           "set xrange [0:sigma_max]\n"
           "set yrange [0:*]\n"
           "set parametric\n"
           "set trange [0:pi]\n"
           "set samples 200\n"
           "plot for [i=1:|sigma3|] (sigma1[i]+sigma3[i])/2 + (sigma1[i]-sigma3[i])/2*cos(t), "
           "(sigma1[i]-sigma3[i])/2*sin(t) with lines lw 2 title sprintf('sigma_3 = %g kPa', "
           "sigma3[i]), \\\n"
           "     t/pi*sigma_max, cohesion + t/pi*sigma_max*tan(friction_angle*pi/180) with lines "
           "lw 2 dt 2 lc rgb 'black' title 'envelope c + sigma tan(phi)'\n"
           "unset parametric\n";
  return p;
}

}  // namespace

int mohr_coulomb_command(const MohrCoulombOptions& options) {
  std::vector<TriaxialPeak> tests;
  MohrCoulombFit fit;
  try {
    if (options.folders.size() < 2) {
      throw InputError(fmt::format(
          "{} result folder(s) given: a Mohr-Coulomb fit needs the triaxial results of at least "
          "two confining pressures",
          options.folders.size()));
    }
    for (const auto& folder : options.folders) tests.push_back(read_triaxial_peak(folder));
    std::vector<double> sigma3, sigma1;
    for (const TriaxialPeak& t : tests) {
      sigma3.push_back(t.confining_pressure);
      sigma1.push_back(t.major_principal_stress());
    }
    try {
      fit = fit_mohr_coulomb(sigma3, sigma1);
    } catch (const std::invalid_argument& e) {
      std::string folders;
      for (const auto& f : options.folders) folders += (folders.empty() ? "" : ", ") + f.string();
      throw InputError(fmt::format("{}: {}", folders, e.what()));
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }

  fmt::print("{:<40} {:>16} {:>20} {:>14}  {}\n", "folder", "sigma_3 [kPa]", "peak deviator [kPa]",
             "sigma_1 [kPa]", "peak");
  bool any_unfinished = false;
  for (const TriaxialPeak& t : tests) {
    any_unfinished = any_unfinished || !t.peak_found;
    fmt::print("{:<40} {:>16.6g} {:>20.6g} {:>14.6g}  {}\n", t.folder.string(),
               t.confining_pressure / 1000, t.peak_deviator / 1000,
               t.major_principal_stress() / 1000,
               t.peak_found ? "found" : "none: deviator at the end strain");
  }
  fmt::print("sigma_1 = a + b sigma_3 over {} tests: a = {:.6g} kPa, b = {:.6g}, R^2 = {:.6f}{}\n",
             fit.tests, fit.intercept / 1000, fit.slope, fit.r_squared,
             fit.tests == 2 ? " (two tests: exact)" : "");
  fmt::print("Mohr-Coulomb: cohesion c = {:.6g} kPa, friction angle phi = {:.4f} deg\n",
             fit.cohesion / 1000, fit.friction_angle / kDegree);
  fmt::print(
      "p-q (p = (sigma_1 + 2 sigma_3)/3, q = sigma_1 - sigma_3): q = {:.6g} kPa + {:.6g} p\n",
      fit.q_intercept / 1000, fit.pq_slope);
  if (any_unfinished) {
    fmt::print(stderr,
               "warning: some tests found no peak before their end strain: their value is the "
               "deviator at the end (a lower bound of the strength)\n");
  }
  if (fit.friction_angle < 0) {
    fmt::print(stderr, "warning: negative friction angle: sigma_1 rises less than sigma_3\n");
  }
  if (fit.cohesion < 0) {
    fmt::print(stderr, "warning: negative cohesion: the envelope meets sigma = 0 below zero\n");
  }

  nlohmann::json list = nlohmann::json::array();
  for (const TriaxialPeak& t : tests) {
    list.push_back({{"folder", t.folder.string()},
                    {"confining_pressure", t.confining_pressure},
                    {"peak_deviator", t.peak_deviator},
                    {"major_principal_stress", t.major_principal_stress()},
                    {"axial_strain_at_peak", t.axial_strain_at_peak},
                    {"peak_found", t.peak_found}});
  }
  const nlohmann::json result = {
      {"program", "micpdem mohr-coulomb"},
      {"tests", list},
      {"fit", "least squares sigma_1 = a + b sigma_3 over the peaks (compression positive, Pa)"},
      {"intercept_a", fit.intercept},
      {"slope_b", fit.slope},
      {"r_squared", fit.r_squared},
      {"friction_angle_deg", fit.friction_angle / kDegree},
      {"cohesion", fit.cohesion},
      {"pq",
       {{"definition", "p = (sigma_1 + 2 sigma_3)/3, q = sigma_1 - sigma_3"},
        {"slope_M", fit.pq_slope},
        {"q_intercept", fit.q_intercept}}},
      {"all_peaks_found", !any_unfinished}};
  const std::filesystem::path folder =
      options.out.has_parent_path() ? options.out.parent_path() : std::filesystem::path(".");
  try {
    std::filesystem::create_directories(folder);
    write_file_atomically(options.out, result.dump(2) + "\n");
    PlotReport report;
    render_plot(folder, mohr_circle_plot(tests, fit, options.out.stem().string()), {}, report);
    if (report.gnuplot_missing) {
      report.warnings.push_back(
          fmt::format("gnuplot not found (Debian package gnuplot-nox): wrote {} but no image",
                      report.scripts.front().string()));
    }
    for (const std::string& w : report.warnings) fmt::print(stderr, "warning: {}\n", w);
    fmt::print("results: {}{}\n", options.out.string(),
               report.images.empty() ? "" : ", " + report.images.front().string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: writing {}: {}\n", options.out.string(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace micpdem
