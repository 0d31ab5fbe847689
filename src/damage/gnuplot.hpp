#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "damage/surface_map.hpp"

namespace micpdem {

struct ImageSize {
  int width = 0, height = 0;  // pixels
};

// Size of a map's PNG: a fixed
// plot width of 480 px (unrolled: 720 px) and the height that keeps the map's aspect ratio
// (clamped to 240-1200 px), plus margins for the title, axes and colour bar.
ImageSize map_image_size(const SurfaceLayout& layout);

// One map image: the cells of `csv` (surface_grid_csv) as filled boxes coloured by the value
// column, on a fixed colour range [low, high] with a colour bar.
struct MapPlot {
  std::filesystem::path csv, png;
  std::string title, colour_label;
  double low = 0, high = 1;
};
// gnuplot commands that draw the plots (pngcairo), each into its png path.
std::string map_gnuplot_script(const SurfaceLayout& layout, const std::vector<MapPlot>& plots);

// gnuplot commands that draw network plots: each segment of `csv` (surface_network_csv) as a line
// coloured by its relative distance change on [low, high], on the layout's extent.
std::string network_gnuplot_script(const SurfaceLayout& layout, const std::vector<MapPlot>& plots);

// Runs `gnuplot script` (no shell) in `folder`, so that the script's file names are relative to it.
// Returns "" on success, else why it failed (gnuplot missing, exit status), so that the caller can
// warn and go on.
std::string run_gnuplot(const std::filesystem::path& folder, const std::string& script);

}  // namespace micpdem
