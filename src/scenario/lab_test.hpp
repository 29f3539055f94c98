// The laboratory tests of section 6: unconfined compression between rigid platens, direct tension with the
// end layers held by grips, and the Brazilian test of a disc between platens. Each measures the platen (grip)
// force and displacement every step and reads E, nu and the strength from the curve.
// 2D: stresses are forces per metre of thickness divided by the specimen width (F / (W t), t = thickness). The
// direct tension test divides by its gauge section instead: the particles' section by the mid plane between
// the grips (gauge_section_area), the width that carries the load.
// The confined compression test (biaxial in 2D, triaxial on a box in 3D) adds a pair of lateral walls on every
// axis across the load, servo-controlled to the confining pressure sigma_3: first all walls (platens too)
// consolidate the specimen isotropically to sigma_3, then the platens are driven as in the unconfined test while
// the lateral walls hold sigma_3 (docs/confined_tests.md). Its stresses are the walls' forces over the present
// areas between the walls.
#pragma once

#include <array>
#include <vector>

#include "analysis/stress_strain.hpp"
#include "scenario/experiment.hpp"

namespace rockdem {

enum class LabTestKind { UnconfinedCompression, DirectTension, Brazilian, ConfinedCompression };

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
    real confining_pressure = 0.0; ///< confined compression: sigma_3, held by the servo-controlled lateral walls [Pa]
};

/// The servo of a wall held at a target stress (PFC's practice): it moves along its inward normal at
/// v = G (sigma_target - sigma), with the gain G = alpha A / (k_w N_c dt) that would close the fraction alpha of
/// the stress error in one step (A: the wall's area, k_w N_c: the stiffness of its N_c touching contacts), capped
/// at v_in inward (pushing the specimen) and v_out outward (following its expansion). A wall touching nothing
/// counts N_c = 1.
struct StressServo {
    real alpha = 0.5;
    real max_inward_speed = 0;   ///< v_in [m/s]
    real max_outward_speed = 0;  ///< v_out [m/s]
    /// The inward speed [m/s] of a wall of `area` [m^2] (2D: per metre of thickness) whose `contacts` touching
    /// contacts of stiffness `stiffness` carry `stress` [Pa], for the target `target` [Pa], at the time step dt.
    real speed(real target, real stress, real area, real stiffness, long contacts, real dt) const;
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
    bool confined() const { return spec_.kind == LabTestKind::ConfinedCompression; }
    // The confined test's walls: walls_[k] = {the wall at the low end of axis k, the one at the high end}
    // (axis_: the platens), their present positions, separations and areas, and the stress on a wall.
    real wall_position(const World<D>& world, int k, int side) const;
    real separation(const World<D>& world, int k) const;
    real wall_area(const World<D>& world, int k) const;
    real wall_stress(const World<D>& world, int k, int side) const;
    void servo_walls(World<D>& world, bool platens) const;
    void measure_consolidation(const World<D>& world);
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
    // Confined compression only (the other tests keep load_start_ = 0 and nothing else).
    std::array<std::array<Index, 2>, D> walls_{};
    StressServo servo_;
    real wall_stiffness_ = 0;     ///< k_n of a wall-rock contact [N/m] (2D: Pa, per metre)
    real load_start_ = 0;         ///< time the axial loading began, after the consolidation [s]; < 0 while consolidating
    real transit_ = 0;            ///< P-wave transit time along the axis [s]
    real consolidation_limit_ = 0;  ///< the consolidation must hold sigma_3 within this time [s]
    real window_start_ = 0;       ///< consolidation: the start of the present averaging window [s]
    long window_steps_ = 0;       ///< its steps so far
    std::array<std::array<real, 2>, D> window_sum_{};  ///< per wall: the sum of its stresses over the window [Pa]
    real closing0_ = 0;           ///< platen closing at the start of the axial loading [m]
    std::array<real, D> separation0_{};  ///< wall separations at the start of the axial loading [m]
    long broken_at_load_start_ = 0;
    real axial_stress_ = 0, lateral_stress_ = 0;  ///< sigma_1 and the lateral walls' mean stress, this step [Pa]
    std::vector<real> lateral_curve_;  ///< per curve point: the lateral walls' mean stress [Pa]
    std::vector<real> lateral_error_;  ///< per curve point: the largest |sigma_wall - sigma_3| of a lateral wall [Pa]
};

}  // namespace rockdem
