#include "scenario/lab_test.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"
#include "scenario/cutting.hpp"
#include "scenario/pictures.hpp"

namespace rockdem {

namespace {

template <int D>
real mean_displacement(const ParticleStore<D>& p, const std::vector<Index>& group, int axis) {
    if (group.empty()) return 0;
    real s = 0;
    for (Index i : group) s += p.position[i][axis] - p.initial_position[i][axis];
    return s / real(group.size());
}

/// The confined test's consolidation ends when every wall's stress, averaged over one P-wave transit time, lies
/// within this fraction of sigma_3.
constexpr real kConsolidationTolerance = 0.01;

}  // namespace

real StressServo::speed(real target, real stress, real area, real stiffness, long contacts, real dt) const {
    const real gain = alpha * area / (stiffness * real(std::max(contacts, 1L)) * dt);
    return std::clamp(gain * (target - stress), -max_outward_speed, max_inward_speed);
}

template <int D>
real gauge_section_area(const ParticleStore<D>& p, int axis, real level, real thickness) {
    Vec<D> lo, hi;  // the section's extent across the axis
    for (int k = 0; k < D; ++k) lo[k] = std::numeric_limits<real>::max(), hi[k] = -lo[k];
    for (Index i = 0; i < p.size(); ++i) {
        const real h = p.position[i][axis] - level, r = p.radius[i];
        if (std::abs(h) >= r) continue;
        const real half_chord = std::sqrt(r * r - h * h);  // the radius of the particle's section
        for (int k = 0; k < D; ++k)
            if (k != axis) lo[k] = std::min(lo[k], p.position[i][k] - half_chord), hi[k] = std::max(hi[k], p.position[i][k] + half_chord);
    }
    real area = D == 2 ? thickness : 1.0;
    for (int k = 0; k < D; ++k)
        if (k != axis) area *= std::max(hi[k] - lo[k], 0.0);
    return area;
}

template <int D>
std::string LabTest<D>::type() const {
    switch (spec_.kind) {
        case LabTestKind::UnconfinedCompression: return "compression";
        case LabTestKind::DirectTension: return "tension";
        case LabTestKind::ConfinedCompression: return D == 2 ? "biaxial" : "triaxial";
        default: return "brazilian";
    }
}

template <int D>
void LabTest<D>::setup(World<D>& world) {
    auto& p = world.particles;
    if (p.size() < 2) throw InputError("", "specimen", "a laboratory test needs a specimen of at least 2 particles");
    const Bounds<D> b = particle_bounds(p);
    real r_max = 0, r_mean = 0;
    for (real r : p.radius) r_max = std::max(r_max, r), r_mean += r / real(p.size());
    length0_ = b.hi[axis_] - b.lo[axis_];
    width0_ = b.hi[0] - b.lo[0];
    if constexpr (D == 2) {
        area_ = width0_ * world.settings.thickness;
    } else {
        area_ = spec_.cross_section > 0 ? spec_.cross_section : width0_ * (b.hi[1] - b.lo[1]);
    }
    diameter_ = length0_;
    bonds_initial_ = world.intact_bond_count();

    const ContactParams rock = world.interactions.get(spec_.rock_material, spec_.rock_material);  // a copy: the table grows below
    // The P-wave transit time sets the ramp: H / c with c ~ sqrt(E/rho) and E ~ k_n (2D) or k_n / r (3D).
    const real density = world.materials[spec_.rock_material].density;
    const real modulus = D == 2 ? rock.normal_stiffness : rock.normal_stiffness / r_mean;
    ramp_ = spec_.ramp_time > 0 ? spec_.ramp_time : 10.0 * length0_ / std::sqrt(modulus / density);
    transit_ = length0_ / std::sqrt(modulus / density);

    const real band = spec_.side_band > 0 ? spec_.side_band : r_max;
    for (Index i = 0; i < p.size(); ++i) {
        if (p.position[i][0] - p.radius[i] < b.lo[0] + band) left_side_.push_back(i);
        if (p.position[i][0] + p.radius[i] > b.hi[0] - band) right_side_.push_back(i);
    }

    if (spec_.kind == LabTestKind::DirectTension) {
        const real grip = spec_.grip_thickness > 0 ? spec_.grip_thickness : 2.0 * r_max;
        if (2 * grip >= length0_)
            throw InputError("", "scenario.grip_thickness", fmt::format("{:g} m grips leave no free length in a {:g} m specimen", grip, length0_));
        for (Index i = 0; i < p.size(); ++i) {
            if (p.position[i][axis_] < b.lo[axis_] + grip) bottom_grip_.push_back(i), p.constraint[i] = Constraint::PrescribedVelocity;
            if (p.position[i][axis_] > b.hi[axis_] - grip) top_grip_.push_back(i), p.constraint[i] = Constraint::PrescribedVelocity;
        }
        for (Index i : bottom_grip_) p.prescribed_velocity[i] = Vec<D>{};
        for (Index i : top_grip_) p.prescribed_velocity[i] = Vec<D>{};
        length0_ -= 2 * grip;  // gauge length: the free part between the grips
        // The load goes through the gauge section, the particles' section by the mid plane between the grips;
        // the bounding box is wider by the lattice's ragged edges (a given 3D cross_section is used as given).
        if (D == 2 || !(spec_.cross_section > 0)) {
            area_ = gauge_section_area(p, axis_, 0.5 * (b.lo[axis_] + b.hi[axis_]), world.settings.thickness);
            if (!(area_ > 0)) throw InputError("", "specimen", "the tension specimen's mid-height section crosses no particle");
        }
        auto outside = [&](Index i) { return p.constraint[i] != Constraint::Free; };
        std::erase_if(left_side_, outside);
        std::erase_if(right_side_, outside);
        return;
    }
    // Platens: rigid planes touching the extreme particles, as stiff as the rock's contacts.
    Material platen;
    platen.name = "platen";
    Index platen_material = world.find_material("platen");
    if (platen_material < 0) platen_material = world.add_material(platen);
    ContactParams c;
    c.normal_stiffness = spec_.platen_stiffness > 0 ? spec_.platen_stiffness : rock.normal_stiffness;
    c.shear_stiffness = spec_.platen_stiffness > 0 ? spec_.platen_stiffness : rock.shear_stiffness;
    c.friction_coefficient = spec_.platen_friction;
    world.set_interaction(spec_.rock_material, platen_material, c);
    Vec<D> lo{}, hi{}, up{}, down{};
    lo[axis_] = b.lo[axis_];
    hi[axis_] = b.hi[axis_];
    up[axis_] = 1;
    down[axis_] = -1;
    bottom_ = world.add_plane("bottom_platen", lo, up, platen_material);
    top_ = world.add_plane("top_platen", hi, down, platen_material);
    if (!confined()) return;

    // Confined: a pair of frictionless lateral walls (as stiff as the platens) on every other axis, touching the
    // specimen, all servo-controlled to sigma_3.
    const real sigma3 = spec_.confining_pressure;
    const real stiffness_modulus = rock_modulus<D>(rock.normal_stiffness, r_mean);
    if (!(sigma3 <= stiffness_modulus))
        throw InputError("", "scenario.confining_pressure",
                         fmt::format("{:g} Pa is outside [0, {:g}] Pa: at most the rock's modulus E* (its contact stiffness "
                                     "k_n = {:g} {} scaled as for the cutting test's confining pressure)",
                                     sigma3, stiffness_modulus, rock.normal_stiffness, D == 2 ? "Pa" : "N/m"));
    Material lateral;
    lateral.name = "lateral_wall";
    Index lateral_material = world.find_material(lateral.name);
    if (lateral_material < 0) lateral_material = world.add_material(lateral);
    ContactParams frictionless = c;  // the platens' stiffness; no friction whatever the platens' is
    frictionless.friction_coefficient = 0;
    world.set_interaction(spec_.rock_material, lateral_material, frictionless);
    walls_[std::size_t(axis_)] = {bottom_, top_};
    for (int k = 0; k < D; ++k) {
        if (k == axis_) continue;
        Vec<D> low{}, high{}, inward_low{}, inward_high{};
        low[k] = b.lo[k], high[k] = b.hi[k], inward_low[k] = 1, inward_high[k] = -1;
        walls_[std::size_t(k)] = {world.add_plane(fmt::format("lateral_wall_-{}", "xyz"[k]), low, inward_low, lateral_material),
                                  world.add_plane(fmt::format("lateral_wall_+{}", "xyz"[k]), high, inward_high, lateral_material)};
    }
    wall_stiffness_ = c.normal_stiffness;
    // A wall pushes the specimen no faster than the platens do (a faster wall, from a gap or after a burst of
    // breaks, strikes it with a stress of about rho c v: 36 MPa at 5 m/s on the paper's rock); it retreats at up
    // to 100 times that, still far below the wave speed, to follow a cracked specimen's dilatancy (its lateral
    // strain rate can exceed the axial one: at 10 times the platen speed the walls fell behind near the peak and
    // the lateral stress reached 24-25 MPa for sigma_3 = 20 MPa on the 145-disc specimen of docs/confined_tests.md).
    servo_.max_inward_speed = spec_.loading_speed;
    servo_.max_outward_speed = 100 * spec_.loading_speed;
    // Consolidation: the walls travel about sigma_3 / E* of the specimen's size at up to v_in; expected within
    // that time plus 10 transit times, it must settle within ten times as long (consolidation_limit_).
    real size = 0;
    for (int k = 0; k < D; ++k) size = std::max(size, b.hi[k] - b.lo[k]);
    consolidation_limit_ = 100 * transit_ + 10 * (sigma3 / stiffness_modulus) * size / servo_.max_inward_speed;
    load_start_ = sigma3 > 0 ? -1.0 : 0.0;  // no confinement: the axial loading starts at once
    for (int k = 0; k < D; ++k) separation0_[std::size_t(k)] = b.hi[k] - b.lo[k];
}

template <int D>
real LabTest<D>::wall_position(const World<D>& world, int k, int side) const {
    return world.primitives[std::size_t(world.walls[std::size_t(walls_[std::size_t(k)][std::size_t(side)])].first_primitive)].vertex[0][k];
}

template <int D>
real LabTest<D>::separation(const World<D>& world, int k) const {
    return wall_position(world, k, 1) - wall_position(world, k, 0);
}

template <int D>
real LabTest<D>::wall_area(const World<D>& world, int k) const {
    real area = D == 2 ? world.settings.thickness : 1.0;
    for (int m = 0; m < D; ++m)
        if (m != k) area *= separation(world, m);
    return area;
}

template <int D>
real LabTest<D>::wall_stress(const World<D>& world, int k, int side) const {
    // The particles push the wall outward, against its inward normal +-e_k: sigma = -F.n / A, compression positive.
    const real force = world.walls[std::size_t(walls_[std::size_t(k)][std::size_t(side)])].force[k];
    return (side == 0 ? -force : force) / wall_area(world, k);
}

template <int D>
void LabTest<D>::servo_walls(World<D>& world, bool platens) const {
    std::vector<long> touching(world.walls.size(), 0);  // N_c of each wall: its contacts that carried a force
    for (std::size_t q = 0; q < world.wall_contacts.size(); ++q)
        if (world.wall_contacts.touching(q)) ++touching[std::size_t(world.primitives[std::size_t(world.wall_contacts.j[q])].wall)];
    for (int k = 0; k < D; ++k) {
        if (k == axis_ && !platens) continue;
        for (int side = 0; side < 2; ++side) {
            const Index w = walls_[std::size_t(k)][std::size_t(side)];
            const real v = servo_.speed(spec_.confining_pressure, wall_stress(world, k, side), wall_area(world, k), wall_stiffness_,
                                        touching[std::size_t(w)], world.time_step());
            Vec<D> velocity{};
            velocity[k] = side == 0 ? v : -v;  // along the inward normal
            world.walls[std::size_t(w)].velocity = velocity;
        }
    }
}

template <int D>
void LabTest<D>::measure_consolidation(const World<D>& world) {
    // Every wall's stress averaged over windows of one transit time (the small specimen's waves average out).
    for (int k = 0; k < D; ++k)
        for (int side = 0; side < 2; ++side) window_sum_[std::size_t(k)][std::size_t(side)] += wall_stress(world, k, side);
    ++window_steps_;
    if (world.time() - window_start_ < transit_) return;
    real error = 0;  // the largest error of a wall's window mean
    for (const auto& pair : window_sum_)
        for (real sum : pair) error = std::max(error, std::abs(sum / real(window_steps_) - spec_.confining_pressure));
    window_start_ = world.time(), window_steps_ = 0, window_sum_ = {};
    if (error <= kConsolidationTolerance * spec_.confining_pressure) {  // consolidated: the axial loading starts
        load_start_ = world.time();
        closing0_ = world.walls[std::size_t(bottom_)].displacement[axis_] - world.walls[std::size_t(top_)].displacement[axis_];
        for (int k = 0; k < D; ++k) separation0_[std::size_t(k)] = separation(world, k);
        broken_at_load_start_ = world.broken_bond_count();
    } else if (world.time() > consolidation_limit_) {
        throw RunError(fmt::format("{} test: the walls' stresses, averaged over a transit time ({:g} s), did not come within "
                                   "{:g}% of the confining pressure {:g} Pa within {:g} s of consolidation (largest error now {:g} Pa)",
                                   type(), transit_, 100 * kConsolidationTolerance, spec_.confining_pressure,
                                   consolidation_limit_, error));
    }
}

template <int D>
real LabTest<D>::current_speed(real time) const {
    return spec_.loading_speed * std::min<real>(1.0, time / ramp_);
}

template <int D>
real LabTest<D>::time_limit(const World<D>&) const {
    // Time to reach max_strain at full speed (the gauge length changes at twice the platen speed), plus the ramp
    // (and the confined test's consolidation at its longest).
    const real loading = ramp_ + 1.2 * spec_.max_strain * length0_ / (2 * spec_.loading_speed);
    return confined() ? consolidation_limit_ + loading : loading;
}

template <int D>
StepEstimate LabTest<D>::expected_steps(const World<D>& world) const {
    // The strain target at full speed; the ramp counts half (the speed rises linearly over it).
    const real loading = 0.5 * ramp_ + spec_.max_strain * length0_ / (2 * spec_.loading_speed);
    const real time = confined() ? 0.1 * consolidation_limit_ + loading : loading;  // the expected consolidation
    return {time / world.time_step(), std::string("scenario.max_strain, scenario.loading_speed, ") +
                                          (spec_.ramp_time > 0 ? "scenario.ramp_time, " : "") +
                                          (confined() ? "scenario.confining_pressure, " : "") + "simulation.time_step"};
}

template <int D>
void LabTest<D>::before_step(World<D>& world) {
    if (confined()) {
        servo_walls(world, load_start_ < 0);  // the platens too while consolidating
        if (load_start_ < 0) return;
    }
    const real v = current_speed(world.time() - load_start_);
    Vec<D> up{};
    up[axis_] = v;
    if (spec_.kind == LabTestKind::DirectTension) {
        for (Index i : top_grip_) world.particles.prescribed_velocity[i] = up;
        for (Index i : bottom_grip_) world.particles.prescribed_velocity[i] = -up;
    } else {
        world.walls[bottom_].velocity = up;
        world.walls[top_].velocity = -up;
    }
}

template <int D>
void LabTest<D>::renumber(const std::vector<Index>& new_index_of_old) {
    // Each group keeps its order (that of the set-up), so that its sums add in the same order.
    for (auto* group : {&bottom_grip_, &top_grip_, &left_side_, &right_side_})
        for (Index& i : *group) i = new_index_of_old[std::size_t(i)];
}

template <int D>
void LabTest<D>::after_step(const World<D>& world) {
    const auto& p = world.particles;
    CurvePoint pt;
    real f_top = 0, f_bottom = 0;
    if (spec_.kind == LabTestKind::DirectTension) {
        // The force the specimen exerts on each grip (pulling it back), summed over the grip's particles.
        for (Index i : top_grip_) f_top -= p.force[i][axis_];
        for (Index i : bottom_grip_) f_bottom += p.force[i][axis_];
        const real opening = mean_displacement(p, top_grip_, axis_) - mean_displacement(p, bottom_grip_, axis_);
        pt.axial_strain = opening / length0_;
    } else {
        f_top = world.walls[top_].force[axis_];
        f_bottom = -world.walls[bottom_].force[axis_];
        const real closing = world.walls[bottom_].displacement[axis_] - world.walls[top_].displacement[axis_];
        pt.axial_strain = closing / length0_;
    }
    const real force = 0.5 * (f_top + f_bottom);
    if (confined()) {
        // sigma_1 and the lateral walls' stresses over the present areas between the walls.
        axial_stress_ = force / wall_area(world, axis_);
        real sum = 0, error = 0;
        for (int k = 0; k < D; ++k)
            for (int side = 0; side < 2 && k != axis_; ++side) {
                const real stress = wall_stress(world, k, side);
                sum += stress, error = std::max(error, std::abs(stress - spec_.confining_pressure));
            }
        lateral_stress_ = sum / real(2 * (D - 1));
        if (load_start_ < 0) {
            measure_consolidation(world);
            return;
        }
        // Strains from the consolidated state; the curve's stress is the deviatoric stress q = sigma_1 - sigma_3.
        const real closing = world.walls[std::size_t(bottom_)].displacement[axis_] - world.walls[std::size_t(top_)].displacement[axis_];
        pt.axial_strain = (closing - closing0_) / separation0_[std::size_t(axis_)];
        // The x walls' separation; with no confinement the walls only follow the particles that touch them (a
        // loose corner particle pushes one out), so the side particles give it, as in the unconfined test.
        pt.lateral_strain = spec_.confining_pressure > 0 ? (separation(world, 0) - separation0_[0]) / separation0_[0]
                                                         : (mean_displacement(p, right_side_, 0) - mean_displacement(p, left_side_, 0)) / width0_;
        pt.stress = axial_stress_ - spec_.confining_pressure;
        lateral_curve_.push_back(lateral_stress_), lateral_error_.push_back(error);
    } else if (spec_.kind == LabTestKind::Brazilian) {
        const real thickness = D == 2 ? world.settings.thickness : area_ / width0_;
        pt.stress = 2.0 * force / (std::numbers::pi * diameter_ * thickness);  // sigma_t = 2F/(pi D t)
    } else {
        pt.stress = force / area_;
    }
    if (!confined()) pt.lateral_strain = (mean_displacement(p, right_side_, 0) - mean_displacement(p, left_side_, 0)) / width0_;
    curve_.push_back(pt);
    platen_mismatch_.push_back(std::abs(force) > 0 ? std::abs(f_top - f_bottom) / std::abs(force) : 0.0);
    last_ = pt;
    peak_ = std::max(peak_, pt.stress);
    // A drop counts as failure only after the speed ramp and once bonds have broken: while the platens seat
    // on a small specimen the force can rise and fall with no damage, and stopping there reads a false peak.
    const bool failing = world.time() - load_start_ > ramp_ && world.broken_bond_count() > broken_at_load_start_;
    if ((failing && peak_ > 0 && pt.stress < spec_.stop_fraction * peak_ && curve_.size() > 10) || pt.axial_strain > spec_.max_strain)
        finished_ = true;
}

template <int D>
std::vector<std::string> LabTest<D>::history_columns() const {
    if (confined())  // strains from the consolidated state (0 while consolidating, loading = 0)
        return {"axial_strain", "lateral_strain", "axial_stress [Pa]", "lateral_stress [Pa]", "deviatoric_stress [Pa]", "loading"};
    return {"axial_strain", "lateral_strain", spec_.kind == LabTestKind::Brazilian ? "tensile_stress [Pa]" : "axial_stress [Pa]"};
}

template <int D>
std::vector<real> LabTest<D>::history_values() const {
    if (confined())
        return {last_.axial_strain, last_.lateral_strain, axial_stress_, lateral_stress_, axial_stress_ - spec_.confining_pressure,
                load_start_ < 0 ? 0.0 : 1.0};
    return {last_.axial_strain, last_.lateral_strain, last_.stress};
}

template <int D>
CurveReading LabTest<D>::reading() const {
    return read_curve(curve_, 0.4, 0.6);
}

template <int D>
nlohmann::json LabTest<D>::results(const World<D>& world) const {
    const CurveReading r = reading();
    nlohmann::json j;
    j["test"] = type();
    j["particles"] = world.particles.size();
    j["bonds_initial"] = bonds_initial_;
    j["bonds_broken"] = world.broken_bond_count();
    j["peak_stress"] = r.peak_stress;
    j["strain_at_peak"] = r.strain_at_peak;
    j["loading_speed"] = spec_.loading_speed;
    j["loading_speed_note"] = "speed of each platen or grip; the gauge length changes at twice this";
    j["strain_rate"] = 2 * spec_.loading_speed / length0_;
    j["ramp_time"] = ramp_;
    j["gauge_length"] = length0_;
    j["width"] = width0_;
    if (spec_.kind == LabTestKind::DirectTension) {
        j["gauge_section"] = area_;
        j["gauge_section_note"] =
            "stress = grip force / gauge_section [m^2]: the particles' section by the mid plane between the grips (2D: their "
            "chords times the thickness; 3D: scenario.cross_section where given)";
    }
    j["reached_stop_rule"] = finished_;
    if (spec_.kind != LabTestKind::Brazilian) {
        j["youngs_modulus"] = r.youngs_modulus;
        j["youngs_modulus_method"] = "least-squares slope of the pre-peak stress-strain curve between 40% and 60% of the peak (E_t50)";
    }
    if (spec_.kind == LabTestKind::UnconfinedCompression) {
        j["poisson_ratio"] = r.poisson_ratio;
        j["poisson_ratio_method"] = "slope of lateral expansion against axial strain on the same window";
        j["compressive_strength"] = r.peak_stress;
    } else if (confined()) {
        const real sigma3 = spec_.confining_pressure;
        j["confining_pressure"] = sigma3;
        j["peak_stress"] = r.peak_stress + sigma3;
        j["peak_deviatoric_stress"] = r.peak_stress;
        j["peak_stress_note"] =
            "peak_stress: the peak axial stress sigma_1 (platen force over the present area between the lateral walls); "
            "peak_deviatoric_stress: its sigma_1 - sigma_3; strains from the consolidated state";
        j["youngs_modulus_method"] =
            "least-squares slope of sigma_1 - sigma_3 against the axial strain between 40% and 60% of its peak (E_t50)";
        j["poisson_ratio"] = r.poisson_ratio;
        j["poisson_ratio_method"] = sigma3 > 0 ? "slope of the lateral walls' separation (x) against the axial strain on the same window"
                                               : "slope of lateral expansion (the side particles, as unconfined) against axial strain on the same window";
        j["consolidation_time"] = load_start_;
        if (!lateral_curve_.empty() && r.peak_index < lateral_curve_.size()) {
            // The servo's hold from the start of the loading to the peak: the largest error of a lateral wall in
            // any step (a burst of bond breaks sends a short wave into the walls), and the mean of that error.
            real largest = 0, sum = 0;
            for (std::size_t k = 0; k <= r.peak_index; ++k) largest = std::max(largest, lateral_error_[k]), sum += lateral_error_[k];
            const real mean = sum / real(r.peak_index + 1);
            j["lateral_stress_at_peak"] = lateral_curve_[r.peak_index];
            j["lateral_stress_max_error"] = largest;
            j["lateral_stress_mean_error"] = mean;
            if (sigma3 > 0) j["lateral_stress_max_relative_error"] = largest / sigma3, j["lateral_stress_mean_relative_error"] = mean / sigma3;
        }
    } else {
        j["tensile_strength"] = r.peak_stress;
    }
    if (!platen_mismatch_.empty() && r.peak_index < platen_mismatch_.size()) {
        // Quasi-static indicator: the two platens' forces agree (A11) at half the peak: the mean of
        // |F_top - F_bottom| / F over the pre-peak steps between 40% and 60% of the peak. The largest single
        // step is reported beside it; a bond break sends a short wave through the specimen at any speed.
        real mismatch = 0, largest = 0;
        std::size_t count = 0;
        for (std::size_t k = 0; k <= r.peak_index; ++k)
            if (curve_[k].stress >= 0.4 * r.peak_stress && curve_[k].stress <= 0.6 * r.peak_stress)
                mismatch += platen_mismatch_[k], largest = std::max(largest, platen_mismatch_[k]), ++count;
        j["platen_force_mismatch_at_half_peak"] = count > 0 ? mismatch / real(count) : 0.0;
        j["platen_force_mismatch_at_half_peak_max"] = largest;
    }
    return j;
}

template <int D>
std::string LabTest<D>::result_table(const World<D>& world) const {
    const CurveReading r = reading();
    std::string s = fmt::format("{} test, {} particles, {} of {} bonds broken\n", type(), world.particles.size(),
                                world.broken_bond_count(), bonds_initial_);
    if (confined()) {
        s += fmt::format("  confining pressure sigma_3  {:10.4g} MPa\n", spec_.confining_pressure / 1e6);
        s += fmt::format("  Young's modulus E (E_t50)   {:10.4g} GPa\n", r.youngs_modulus / 1e9);
        s += fmt::format("  Poisson's ratio             {:10.4g}\n", r.poisson_ratio);
        s += fmt::format("  peak axial stress sigma_1   {:10.4g} MPa at strain {:.4g}\n", (r.peak_stress + spec_.confining_pressure) / 1e6,
                         r.strain_at_peak);
        s += fmt::format("  peak sigma_1 - sigma_3      {:10.4g} MPa\n", r.peak_stress / 1e6);
    } else if (spec_.kind == LabTestKind::UnconfinedCompression) {
        s += fmt::format("  Young's modulus E (E_t50)   {:10.4g} GPa\n", r.youngs_modulus / 1e9);
        s += fmt::format("  Poisson's ratio             {:10.4g}\n", r.poisson_ratio);
        s += fmt::format("  compressive strength        {:10.4g} MPa at strain {:.4g}\n", r.peak_stress / 1e6, r.strain_at_peak);
    } else if (spec_.kind == LabTestKind::DirectTension) {
        s += fmt::format("  Young's modulus E (E_t50)   {:10.4g} GPa\n", r.youngs_modulus / 1e9);
        s += fmt::format("  tensile strength            {:10.4g} MPa at strain {:.4g}\n", r.peak_stress / 1e6, r.strain_at_peak);
    } else {
        s += fmt::format("  tensile strength 2F/(pi D t) {:9.4g} MPa\n", r.peak_stress / 1e6);
    }
    s += fmt::format("  platen/grip speed           {:10.4g} m/s each\n", spec_.loading_speed);
    return s;
}

template <int D>
void LabTest<D>::save(CheckpointWriter& out) const {
    out.tag("LABT");
    out.value<std::int32_t>(axis_), out.value(bottom_), out.value(top_);
    out.array(bottom_grip_), out.array(top_grip_), out.array(left_side_), out.array(right_side_);
    out.value(length0_), out.value(width0_), out.value(area_), out.value(diameter_), out.value(ramp_);
    out.value<std::int64_t>(bonds_initial_);
    out.array(curve_), out.array(platen_mismatch_);
    out.value(peak_), out.flag(finished_), out.value(last_);
    if (!confined()) return;
    out.tag("CONF");
    for (const auto& pair : walls_) out.value(pair[0]), out.value(pair[1]);
    out.value(load_start_), out.value(transit_), out.value(consolidation_limit_), out.value(window_start_), out.value(closing0_);
    out.value<std::int64_t>(window_steps_);
    for (const auto& pair : window_sum_) out.value(pair[0]), out.value(pair[1]);
    for (real s : separation0_) out.value(s);
    out.value<std::int64_t>(broken_at_load_start_);
    out.value(axial_stress_), out.value(lateral_stress_);
    out.array(lateral_curve_), out.array(lateral_error_);
}

template <int D>
void LabTest<D>::load(CheckpointReader& in, const World<D>& world) {
    in.tag("LABT");
    const auto axis = in.value<std::int32_t>();
    const auto bottom = in.value<Index>(), top = in.value<Index>();
    auto bottom_grip = in.array<Index>("bottom grip"), top_grip = in.array<Index>("top grip");
    auto left = in.array<Index>("left side"), right = in.array<Index>("right side");
    const Index n = world.particles.size(), walls = Index(world.walls.size());
    for (const auto* group : {&bottom_grip, &top_grip, &left, &right})
        for (Index i : *group)
            if (i < 0 || i >= n) in.fail("laboratory test: a particle index is out of range");
    const bool platens = spec_.kind != LabTestKind::DirectTension;
    if (axis != axis_ || (platens && (bottom < 0 || bottom >= walls || top < 0 || top >= walls)))
        in.fail("laboratory test: the loading axis or a platen does not match the scenario");
    real length0, width0, area, diameter, ramp;
    in.value(length0), in.value(width0), in.value(area), in.value(diameter), in.value(ramp);
    const long bonds_initial = long(in.value<std::int64_t>());
    auto curve = in.array<CurvePoint>("stress-strain curve");
    auto mismatch = in.array<real>("platen mismatch", curve.size());
    const real peak = in.value<real>();
    const bool finished = in.flag();
    const CurvePoint last = in.value<CurvePoint>();
    using R = CheckpointReader;
    for (real v : {length0, width0, area}) in.check(v, "lab_test.specimen_size", nullptr, -1, R::Range{0, kMaxMagnitude * kMaxMagnitude, "m or m^2", true});
    in.check(diameter, "lab_test.diameter", nullptr, -1, R::Range{0, kMaxMagnitude, "m"});
    in.check(ramp, "lab_test.ramp_time", nullptr, -1, R::non_negative("s"));
    if (bonds_initial < 0) in.refuse("lab_test.bonds_initial", nullptr, -1, fmt::format("{} is below 0", bonds_initial));
    auto check_point = [&](const CurvePoint& c, const char* entry, long k) {
        in.check(c.axial_strain, "lab_test.curve.axial_strain", entry, k, R::finite(""));
        in.check(c.lateral_strain, "lab_test.curve.lateral_strain", entry, k, R::finite(""));
        in.check(c.stress, "lab_test.curve.stress", entry, k, R::finite("Pa"));
    };
    for (std::size_t k = 0; k < curve.size(); ++k) check_point(curve[k], "point", long(k));
    check_point(last, nullptr, -1);
    in.check_each(mismatch, "lab_test.platen_mismatch", "point", R::finite(""));
    in.check(peak, "lab_test.peak", nullptr, -1, R::finite("Pa"));
    bottom_ = bottom, top_ = top;
    bottom_grip_ = std::move(bottom_grip), top_grip_ = std::move(top_grip);
    left_side_ = std::move(left), right_side_ = std::move(right);
    length0_ = length0, width0_ = width0, area_ = area, diameter_ = diameter, ramp_ = ramp;
    bonds_initial_ = bonds_initial;
    curve_ = std::move(curve), platen_mismatch_ = std::move(mismatch);
    peak_ = peak, finished_ = finished, last_ = last;
    if (!confined()) return;
    in.tag("CONF");
    std::array<std::array<Index, 2>, D> confined_walls{};
    for (auto& pair : confined_walls)
        for (Index& w : pair) {
            in.value(w);
            if (w < 0 || w >= walls) in.fail("confined test: a lateral wall does not match the scenario");
        }
    real load_start, transit, limit, window_start, closing0;
    in.value(load_start), in.value(transit), in.value(limit), in.value(window_start), in.value(closing0);
    const long window_steps = long(in.value<std::int64_t>());
    std::array<std::array<real, 2>, D> window_sum{};
    for (auto& pair : window_sum) in.value(pair[0]), in.value(pair[1]);
    std::array<real, D> separation0{};
    for (real& s : separation0) in.value(s);
    const long broken_at_load_start = long(in.value<std::int64_t>());
    real axial_stress, lateral_stress;
    in.value(axial_stress), in.value(lateral_stress);
    auto lateral_curve = in.array<real>("lateral stress", curve_.size());
    auto lateral_error = in.array<real>("lateral stress error", curve_.size());
    for (real v : {load_start, window_start, closing0, axial_stress, lateral_stress}) in.check(v, "lab_test.confined_state", nullptr, -1, R::finite(""));
    for (const auto& pair : window_sum) in.check_each(std::vector<real>(pair.begin(), pair.end()), "lab_test.window_sum", "wall", R::finite("Pa"));
    if (window_steps < 0) in.refuse("lab_test.window_steps", nullptr, -1, fmt::format("{} is below 0", window_steps));
    for (real v : {transit, limit}) in.check(v, "lab_test.consolidation_time", nullptr, -1, R::non_negative("s"));
    for (real v : separation0) in.check(v, "lab_test.wall_separation", nullptr, -1, R::Range{0, kMaxMagnitude, "m", true});
    if (broken_at_load_start < 0) in.refuse("lab_test.broken_at_load_start", nullptr, -1, fmt::format("{} is below 0", broken_at_load_start));
    in.check_each(lateral_curve, "lab_test.lateral_stress", "point", R::finite("Pa"));
    in.check_each(lateral_error, "lab_test.lateral_stress_error", "point", R::finite("Pa"));
    walls_ = confined_walls;
    load_start_ = load_start, transit_ = transit, consolidation_limit_ = limit, closing0_ = closing0;
    window_start_ = window_start, window_steps_ = window_steps, window_sum_ = window_sum;
    separation0_ = separation0, broken_at_load_start_ = broken_at_load_start;
    axial_stress_ = axial_stress, lateral_stress_ = lateral_stress;
    lateral_curve_ = std::move(lateral_curve), lateral_error_ = std::move(lateral_error);
}

template <int D>
void LabTest<D>::write_files(const World<D>& world, const std::string& dir) const {
    std::vector<double> strain, stress;
    for (const auto& p : curve_) strain.push_back(p.axial_strain), stress.push_back(p.stress);
    const CurveReading r = reading();
    write_lab_test_pictures<D>(dir, world, type(), strain, stress, spec_.kind == LabTestKind::Brazilian ? 0.0 : r.youngs_modulus,
                               confined() ? "sigma_1 - sigma_3 [MPa]" : "stress [MPa]");
}

template class LabTest<2>;
template class LabTest<3>;
template real gauge_section_area<2>(const ParticleStore<2>&, int, real, real);
template real gauge_section_area<3>(const ParticleStore<3>&, int, real, real);

}  // namespace rockdem
