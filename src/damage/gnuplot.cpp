#include "damage/gnuplot.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

extern char** environ;

namespace micpdem {

ImageSize map_image_size(const SurfaceLayout& layout) {
  const double width = layout.u_max - layout.u_min, height = layout.z_max - layout.z_min;
  const int plot_width = layout.view == SurfaceView::kUnrolled ? 720 : 480;
  const int plot_height =
      width > 0 ? static_cast<int>(std::lround(plot_width * height / width)) : 480;
  // Margins: 170 px for the axis labels and the colour bar, 110 px for the title and the x axis.
  return {plot_width + 170, std::clamp(plot_height, 240, 1200) + 110};
}

namespace {
// A gnuplot single-quoted string: only the quote itself needs doubling.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// The start of every map and network script: terminal, equal axes in mm, the palette.
std::string view_header(const SurfaceLayout& layout, const char* what) {
  const ImageSize size = map_image_size(layout);
  return fmt::format(
      "# micpdem {} (docs/damage.md); run: gnuplot this_file\n"
      "set terminal pngcairo size {},{} font 'sans,11'\n"
      "set datafile separator ','\n"
      "set size ratio -1\n"
      "set xrange [{}:{}]\nset yrange [{}:{}]\n"
      "set xlabel '{} [mm]'\nset ylabel 'height z [mm]'\n"
      "set palette defined (0 '#30123b', 0.25 '#4686fb', 0.5 '#1ae4b6', 0.75 '#faba39', "
      "1 '#7a0403')\n"
      "unset key\n",
      what, size.width, size.height, layout.u_min * 1e3, layout.u_max * 1e3, layout.z_min * 1e3,
      layout.z_max * 1e3,
      layout.view == SurfaceView::kUnrolled ? "arc length R theta" : "x (camera on -y)");
}

// The colour bar's range; a flat one would make gnuplot refuse the colour bar, so it is widened
// symmetrically.
std::pair<double, double> colour_range(const MapPlot& p) {
  if (p.high > p.low) return {p.low, p.high};
  const double pad = std::max(1e-12, 1e-6 * std::abs(p.low));
  return {p.low - pad, p.high + pad};
}
}  // namespace

std::string map_gnuplot_script(const SurfaceLayout& layout, const std::vector<MapPlot>& plots) {
  std::string s = view_header(layout, "surface maps") + "set style fill solid 1.0 noborder\n";
  const double du = 0.5e3 * layout.cell_u(), dz = 0.5e3 * layout.cell_z();
  for (const MapPlot& p : plots) {
    const auto [low, high] = colour_range(p);
    s += fmt::format(
        "set output {}\nset title {} noenhanced\nset cblabel {} noenhanced\nset cbrange [{}:{}]\n"
        "plot {} skip 1 using ($1*1e3):($2*1e3):({}):({}):3 with boxxyerror fillcolor palette\n",
        quoted(p.png.string()), quoted(p.title), quoted(p.colour_label), low, high,
        quoted(p.csv.string()), du, dz);
  }
  s += "unset output\n";
  return s;
}


std::string network_gnuplot_script(const SurfaceLayout& layout, const std::vector<MapPlot>& plots) {
  std::string s = view_header(layout, "inter-grain networks");
  for (const MapPlot& p : plots) {
    const auto [low, high] = colour_range(p);
    // Separated pairs (column 6) drawn again, thicker, so that the cracks stand out as in the
    // study; filtered on x (an undefined colour column would drop the palette of the whole plot).
    s += fmt::format(
        "set output {}\nset title {} noenhanced\nset cblabel {} noenhanced\nset cbrange [{}:{}]\n"
        "plot {} skip 1 using ($1*1e3):($2*1e3):(($3-$1)*1e3):(($4-$2)*1e3):5 "
        "with vectors nohead lw 1 lc palette, \\\n"
        "     {} skip 1 using ($6 > 0 ? $1*1e3 : NaN):($2*1e3):(($3-$1)*1e3):(($4-$2)*1e3):5 "
        "with vectors nohead lw 3 lc palette\n",
        quoted(p.png.string()), quoted(p.title), quoted(p.colour_label), low, high,
        quoted(p.csv.string()), quoted(p.csv.string()));
  }
  s += "unset output\n";
  return s;
}

std::string run_gnuplot(const std::filesystem::path& folder, const std::string& script) {
  const std::string program = "gnuplot";
  const std::string file = script;
  char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(file.c_str()), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return fmt::format("cannot start gnuplot: {}", std::strerror(spawned));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return fmt::format("waiting for gnuplot: {}", std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return "gnuplot is not installed";
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return fmt::format("gnuplot {} failed (status {})", file, status);
  }
  return "";
}

}  // namespace micpdem
