// Pictures (PNG, drawn with Cairo): a snapshot of the particles, and a line plot of curves such as the
// cutting force against the tool travel.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/world.hpp"

namespace rockdem {

/// What a snapshot's particle colours show.
enum class Colouring {
    IntactBondFraction,  ///< grey while all bonds hold; orange to red as the share of broken bonds grows
    Fragment,            ///< the largest fragment grey, each other multi-particle fragment its own colour
    Speed,               ///< |v| on a viridis scale from 0 to the largest speed
};

struct SnapshotOptions {
    /// 3D: the axis the view looks along (orthographic). 1 (default): x to the right, z up (the cutting
    /// plane, seen from -y); 2: x to the right, y up; 0: y to the right, z up. Ignored in 2D (x right, y up).
    int view_axis = 1;
    int long_side = 1000;  ///< image size of the longer side [px]
    /// The view's corners in view coordinates (h, v) [m], used as given when max > min on both axes; by
    /// default the view holds the particles (all but far outliers) and the walls near them.
    std::array<double, 2> window_min{}, window_max{};
    /// 3D: draw only the particles whose centre lies in [slice_min, slice_max] along the view axis (world
    /// coordinate [m]), a section through the specimen; used when slice_max > slice_min. Walls are all drawn.
    double slice_min = 0, slice_max = 0;
};

/// Where a snapshot put the world: the pixel of the view coordinates (h, v) (the world coordinates along
/// the horizontal and vertical axes) is (origin_x + scale h, origin_y - scale v).
struct SnapshotFrame {
    int width = 0, height = 0;
    int horizontal_axis = 0, vertical_axis = 1;
    double scale = 0;  ///< [px/m]
    double origin_x = 0, origin_y = 0;
    std::array<double, 2> pixel(double h, double v) const { return {origin_x + scale * h, origin_y - scale * v}; }
};

/// A PNG of the particles: discs to scale in 2D, shaded spheres drawn back to front in 3D; the broken bonds
/// as short dark marks across their contact points while the crack is still narrow; walls and tools as
/// thick dark lines and filled polygons (planes clipped to the view); a title, the time and counts, a
/// legend and a scale bar in mm. Returns where the world was drawn. Throws RunError when the file cannot
/// be written.
template <int D>
SnapshotFrame write_particle_snapshot(const std::string& path, const World<D>& world, Colouring colouring,
                                      const std::string& title, const SnapshotOptions& options = {});

struct CurveSeries {
    std::string name;
    std::vector<double> x, y;  ///< same length; a non-finite value breaks the line
};

struct ReferenceLine {
    std::string name;  ///< legend entry, e.g. "Evans (0.762 MN)"
    double value = 0;  ///< y value of the horizontal dashed line
};

/// A line plot PNG (about 900 x 600 px) of one or more curves, with axes, round tick values, axis labels,
/// a legend (in the corner with the least data) and dashed horizontal reference lines.
void write_curve_plot(const std::string& path, const std::vector<CurveSeries>& series, const std::string& x_label,
                      const std::string& y_label, const std::string& title,
                      const std::vector<ReferenceLine>& reference_lines = {});

/// Round tick values (1, 2 or 5 x 10^k apart) inside [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace rockdem
