// The laboratory tests of section 6: unconfined compression between rigid platens, direct tension with the
// end layers held by grips, and the Brazilian test of a disc between platens. Each measures the platen (grip)
// force and displacement every step and reads E, nu and the strength from the curve.
// 2D: stresses are forces per metre of thickness divided by the specimen width (F / (W t), t = thickness). The
// direct tension test divides by its gauge section instead: the particles' section by the mid plane between
// the grips (gauge_section_area), the width that carries the load.
#pragma once

#include <vector>

#include "analysis/stress_strain.hpp"
#include "scenario/experiment.hpp"

namespace rockdem {

enum class LabTestKind { UnconfinedCompression, DirectTension, Brazilian };

struct LabTestSpec {
    LabTestKind kind = LabTestKind::UnconfinedCompression;
    Index rock_material = 0;
    real loading_speed = 0.05;     ///< speed of each platen or grip [m/s]; the gap closes (opens) at twice this
    real ramp_time = 0;            ///< the speed rises linearly over this time [s]; 0: 10 P-wave transit times
    real stop_fraction = 0.7;      ///< stop once the stress has fallen below this fraction of the peak
    real max_strain = 0.05;        ///< stop at this axial strain in any case
    real platen_friction = 0.0;    ///< mu between platens and rock (0: frictionless, no end confinement)
    real platen_stiffness = 0.0;   ///< k_n = k_t of platen-rock contacts; 0: the rock-rock k_n
    real grip_thickness = 0.0;     ///< tension: thickness of each gripped end layer [m]; 0: 2 r_max
    real side_band = 0.0;          ///< particles within this distance of a free side give the lateral strain; 0: r_max
    real cross_section = 0.0;      ///< loaded area (3D) [m^2]; 0: the bounding box (tension: the gauge section)
};

/// The gauge section [m^2]: the extent across the axis of the particles' section by the plane x_axis = level,
/// from its first to its last solid point. A particle that the plane cuts at a distance h < r from its centre
/// is cut along a chord (2D) or a disc (3D) of half-width sqrt(r^2 - h^2). 2D: the width from the chords' first
/// to their last end, times `thickness`; 3D: the rectangle of the discs' extents along the other two axes (a
/// box specimen's section). On a hexagonal lattice of rows of N touching discs, every other row shifted by r,
/// it is N 2r whether the plane runs through a row of centres or midway between two rows: the width the
/// lattice's columns carry, where the bounding box adds the shifted rows' r.
template <int D>
real gauge_section_area(const ParticleStore<D>& particles, int axis, real level, real thickness);

template <int D>
class LabTest : public Experiment<D> {
public:
    explicit LabTest(LabTestSpec spec) : spec_(spec) {}
    std::string type() const override;
    void setup(World<D>& world) override;
    void before_step(World<D>& world) override;
    void after_step(const World<D>& world) override;
    void renumber(const std::vector<Index>& new_index_of_old) override;
    bool finished() const override { return finished_; }
    real time_limit(const World<D>& world) const override;
    StepEstimate expected_steps(const World<D>& world) const override;
    std::vector<std::string> history_columns() const override;
    std::vector<real> history_values() const override;
    nlohmann::json results(const World<D>& world) const override;
    std::string result_table(const World<D>& world) const override;
    /// failure_mode.png and stress_strain.png.
    void write_files(const World<D>& world, const std::string& dir) const override;
    void save(CheckpointWriter& out) const override;
    void load(CheckpointReader& in, const World<D>& world) override;

    const std::vector<CurvePoint>& curve() const { return curve_; }
    CurveReading reading() const;

private:
    real current_speed(real time) const;
    LabTestSpec spec_;
    int axis_ = D - 1;  ///< loading axis: y in 2D, z in 3D
    Index bottom_ = -1, top_ = -1;  ///< platen walls (compression, Brazilian)
    std::vector<Index> bottom_grip_, top_grip_, left_side_, right_side_;
    real length0_ = 0;   ///< initial gauge length along the axis [m]
    real width0_ = 0;    ///< initial width across the axis [m]
    real area_ = 0;      ///< loaded area [m^2] (2D: width x thickness; tension: the gauge section)
    real diameter_ = 0;  ///< Brazilian disc diameter [m]
    real ramp_ = 0;
    long bonds_initial_ = 0;
    std::vector<CurvePoint> curve_;
    std::vector<real> platen_mismatch_;  ///< |F_top - F_bottom| / mean, per curve point
    real peak_ = 0;
    bool finished_ = false;
    CurvePoint last_{};
};

}  // namespace rockdem
