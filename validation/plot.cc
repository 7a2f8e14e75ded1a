#include "validation/plot.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "model/io/atomic_file.h"
#include "model/units.h"

namespace yawlab {
namespace {

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";  // gnuplot's escape inside single quotes
    else
      out += c;
  }
  return out + "'";
}
}  // namespace

std::vector<std::string> SeriesColours(size_t n) {
  // A palette whose neighbours are easy to tell apart (Set1).
  static const char* set1[] = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3",
                               "#ff7f00", "#a65628", "#f781bf", "#999999"};
  std::vector<std::string> out;
  if (n <= 8) {
    for (size_t i = 0; i < n; ++i) out.push_back(set1[i]);
    return out;
  }
  std::set<std::string> used;
  for (size_t i = 0; i < n; ++i) {
    // HSV with hue i/n, saturation 0.85, value alternating 0.90 / 0.65.
    const double h = 6.0 * static_cast<double>(i) / static_cast<double>(n);
    const double v = i % 2 == 0 ? 0.90 : 0.65, s = 0.85;
    const double c = v * s, x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0)), m = v - c;
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h) % 6) {
      case 0:
        r = c, g = x;
        break;
      case 1:
        r = x, g = c;
        break;
      case 2:
        g = c, b = x;
        break;
      case 3:
        g = x, b = c;
        break;
      case 4:
        r = x, b = c;
        break;
      default:
        r = c, b = x;
        break;
    }
    long rgb = (std::lround(255.0 * (r + m)) << 16) | (std::lround(255.0 * (g + m)) << 8) |
               std::lround(255.0 * (b + m));
    std::string hex;
    for (;;) {  // quantised to 8 bits a channel, two hues could meet: step to the next free one
      hex = fmt::format("#{:06x}", rgb & 0xffffff);
      if (used.insert(hex).second) break;
      rgb = (rgb + 1) & 0xffffff;
    }
    out.push_back(hex);
  }
  return out;
}

std::vector<PlotSeries> YawRateSeries(
    const std::vector<std::pair<std::string, std::string>>& traces) {
  const std::vector<std::string> colours = SeriesColours(traces.size());
  std::vector<PlotSeries> series;
  for (size_t i = 0; i < traces.size(); ++i) {
    const auto& [label, csv] = traces[i];
    const std::string colour = " lc rgb '" + colours[i] + "'";
    series.push_back({csv, "t_s", "yaw_rate_radps", label, kRadToDeg, "lines lw 2" + colour});
    series.push_back({csv, "t_s", "yaw_rate_ref_radps", label + " reference r_d", kRadToDeg,
                      "lines lw 1.5 dt 2" + colour});
  }
  return series;
}

std::string PlotScript(const PlotSpec& spec, const std::string& png_path) {
  std::string script;
  script += "set terminal pngcairo size 1000,600 noenhanced font ',11'\n";
  script += "set output " + Quote(png_path) + "\n";
  script += "set datafile separator ','\n";
  script += "set datafile missing ''\n";
  script += "set title " + Quote(spec.title) + "\n";
  script += "set xlabel " + Quote(spec.x_label) + "\n";
  script += "set ylabel " + Quote(spec.y_label) + "\n";
  script += "set grid\nset key outside right top\n";
  // One distinct colour per series (gnuplot numbers every plot element), drawn a little thicker.
  const std::vector<std::string> palette = SeriesColours(std::max<size_t>(8, spec.series.size()));
  for (size_t i = 0; i < palette.size(); ++i) {
    script += "set linetype " + std::to_string(i + 1) + " lc rgb '" + palette[i] + "' lw 2\n";
  }
  script += "set linetype cycle " + std::to_string(palette.size()) + "\n";
  for (const std::string& c : spec.extra_commands) script += c + "\n";
  script += "plot ";
  for (size_t i = 0; i < spec.series.size(); ++i) {
    const PlotSeries& s = spec.series[i];
    if (i > 0) script += ", \\\n     ";
    const std::string scale = fmt::format("{:.12g}", s.y_scale);
    script += Quote(s.csv_file) + " using (column(" + Quote(s.x_column) + ")):(column(" +
              Quote(s.y_column) + ")*" + scale + ") with " + s.style + " title " + Quote(s.label);
  }
  script += "\n";
  return script;
}

bool RenderPlot(const PlotSpec& spec, const std::string& png_path, std::string* error) {
  const std::string tmp_png = png_path + ".tmp." + std::to_string(getpid()) + ".png";
  const std::string script = PlotScript(spec, tmp_png);
  const std::string script_path = png_path + ".tmp." + std::to_string(getpid()) + ".gp";
  try {
    WriteFileAtomic(script_path, script);
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return false;
  }
  const std::string cmd = "gnuplot " + Quote(script_path) + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  std::remove(script_path.c_str());
  if (rc != 0) {
    std::remove(tmp_png.c_str());
    if (error) *error = "gnuplot failed (is gnuplot-nox installed?) for " + png_path;
    return false;
  }
  if (std::rename(tmp_png.c_str(), png_path.c_str()) != 0) {
    std::remove(tmp_png.c_str());
    if (error) *error = "cannot rename plot into " + png_path;
    return false;
  }
  return true;
}

std::vector<std::string> RenderStandardPlots(
    const std::vector<std::pair<std::string, std::string>>& traces, const std::string& out_dir,
    const std::string& title_prefix, bool with_coordination, const PhasePlaneCoefficients& boundary,
    std::vector<std::string>* errors) {
  struct Figure {
    const char* file;
    const char* title;
    const char* y_label;
    std::vector<std::pair<const char*, const char*>> columns;  // (column, suffix of the label)
    double scale;
  };
  const std::vector<Figure> figures = {
      {"yaw_rate.png",
       "yaw rate vs reference",
       "yaw rate (deg/s)",
       {{"yaw_rate_radps", ""}},
       kRadToDeg},
      {"sideslip.png", "sideslip with its bounds", "beta (deg)", {{"beta_rad", ""}}, kRadToDeg},
      {"lateral_acceleration.png", "lateral acceleration", "ay (m/s^2)", {{"ay_mps2", ""}}, 1.0},
      {"brake_torque.png",
       "rear brake torques",
       "brake torque (N*m)",
       {{"brake_rl_Nm", " rl"}, {"brake_rr_Nm", " rr"}},
       1.0},
      {"afs.png", "AFS correction (road wheel)", "AFS (deg)", {{"afs_rad", ""}}, kRadToDeg},
      {"chi_rho.png",
       "stability index chi and coordination weight rho",
       "chi, rho (-)",
       {{"chi", " chi"}, {"rho", " rho"}},
       1.0},
  };
  std::vector<std::string> written;
  for (const Figure& f : figures) {
    if (!with_coordination && std::string(f.file) == "chi_rho.png") continue;
    PlotSpec spec;
    spec.title = title_prefix + f.title;
    spec.x_label = "t (s)";
    spec.y_label = f.y_label;
    if (std::string(f.file) == "yaw_rate.png") {
      spec.series = YawRateSeries(traces);  // each run against its own reference
    } else {
      for (const auto& [label, csv] : traces) {
        for (const auto& [column, suffix] : f.columns) {
          spec.series.push_back({csv, "t_s", column, label + suffix, f.scale});
        }
      }
    }
    if (!traces.empty()) {
      const std::string& csv = traces.front().second;
      if (std::string(f.file) == "sideslip.png") {
        spec.series.push_back(
            {csv, "t_s", "beta_bound_rad", "bound", kRadToDeg, "lines dt 2 lc rgb 'black'"});
        spec.series.push_back(
            {csv, "t_s", "beta_bound_rad", "-bound", -kRadToDeg, "lines dt 2 lc rgb 'black'"});
      }
    }
    const std::string path = out_dir + "/" + f.file;
    std::string error;
    if (RenderPlot(spec, path, &error)) {
      written.push_back(path);
    } else if (errors) {
      errors->push_back(error);
    }
  }
  // The beta - beta_dot phase plane with the stability region of eq. 50: |c_bd*bd + c_b*b| < 1.
  PlotSpec phase;
  phase.title =
      title_prefix + "phase plane (eq. 50 region of the vehicle between the dashed lines)";
  phase.x_label = "beta (rad)";
  phase.y_label = "beta_dot (rad/s)";
  phase.extra_commands = {"set key outside right top", "set xrange [-0.3:0.3]",
                          "set yrange [-1.5:1.5]"};
  for (const auto& [label, csv] : traces) {
    phase.series.push_back({csv, "beta_rad", "beta_dot_radps", label, 1.0});
  }
  // The two boundary lines beta_dot = (+-1 - c_b*beta)/c_bd, drawn as arrows over the range.
  phase.extra_commands.push_back(fmt::format(
      "f1(x) = (1 - {:.6g}*x)/{:.6g}", boundary.beta_coefficient, boundary.beta_dot_coefficient_s));
  phase.extra_commands.push_back(fmt::format("f2(x) = (-1 - {:.6g}*x)/{:.6g}",
                                             boundary.beta_coefficient,
                                             boundary.beta_dot_coefficient_s));
  phase.extra_commands.push_back(
      "set arrow from -0.3,f1(-0.3) to 0.3,f1(0.3) nohead dt 2 lc rgb 'black'");
  phase.extra_commands.push_back(
      "set arrow from -0.3,f2(-0.3) to 0.3,f2(0.3) nohead dt 2 lc rgb 'black'");
  const std::string path = out_dir + "/phase_plane.png";
  std::string error;
  if (RenderPlot(phase, path, &error)) {
    written.push_back(path);
  } else if (errors) {
    errors->push_back(error);
  }
  return written;
}

PhasePlaneCoefficients ScenarioPhasePlane(const Scenario& scenario) {
  return VehiclePhasePlane(scenario.vehicle, scenario.friction.Nominal(0.0, 0.0),
                           scenario.initial_speed_mps);
}

}  // namespace yawlab
