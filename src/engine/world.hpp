// World<D>: the particles, their contacts, the walls and the materials of one simulation, and the time step
// that advances them (World::step, read top to bottom). D = 2 for discs (per metre of thickness), 3 for
// spheres; one code path for both.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "contact/brittle.hpp"
#include "contact/interaction_table.hpp"
#include "contact/pair_arrays.hpp"
#include "core/vec.hpp"
#include "engine/confining_pressure.hpp"
#include "engine/damping.hpp"
#include "engine/integration.hpp"
#include "engine/time_step.hpp"
#include "geometry/wall.hpp"
#include "model/contact_list.hpp"
#include "model/material.hpp"
#include "model/particles.hpp"
#include "neighbour/cell_grid.hpp"

namespace rockdem {

template <int D>
struct WorldSettings {
    real thickness = 1.0;          ///< out-of-plane thickness of a disc [m] (2D only; per metre by default)
    Vec<D> gravity{};              ///< [m/s^2]
    bool auto_time_step = true;    ///< dt = time_step_safety x the critical time step estimate
    real time_step = 0;            ///< fixed dt [s] when auto_time_step is false
    real time_step_safety = 0.8;   ///< fraction of the estimate used by the automatic step, in (0, 1]
    bool allow_unstable_time_step = false;  ///< accept a fixed dt above the estimate (with a warning)
    DampingForm damping_form = DampingForm::NonViscous;
    real neighbour_skin = 0;       ///< Verlet skin [m]; 0: 0.1 x the smallest radius
    /// Renumber the particles along the space-filling curve at the first neighbour-list rebuild at least this
    /// many steps after the last renumbering (0: never). The World's numbering then changes during a run:
    /// whoever holds particle indices remaps them with renumbering() (the run loop does it for the
    /// experiments); particles.id keeps the input's numbers.
    long renumber_interval = 0;
    /// Pressure p on the rock's exposed surface [Pa] (engine/confining_pressure.hpp), found anew at every
    /// neighbour-list rebuild; 0: off, and then nothing is done.
    real confining_pressure = 0;
};

/// A particle to add; its mass and inertia follow from the material's density (and the 2D thickness).
template <int D>
struct ParticleSpec {
    Vec<D> position{};
    Vec<D> velocity{};          ///< taken as v^(-1/2), the first half-step velocity of Eq. (5)
    Spin<D> angular_velocity{}; ///< taken as w^(-1/2)
    real radius = 0;
    Index material = 0;
    Constraint constraint = Constraint::Free;
    bool rotation_locked = false;
};

/// One broken bond, as recorded in the crack log (i, j: particle indices, remapped when the World renumbers).
template <int D>
struct BondBreak {
    real time = 0;
    long step = 0;
    Index i = 0, j = 0;
    Vec<D> point{};            ///< contact point [m]
    BreakMode mode = BreakMode::None;
    real normal_force = 0;     ///< trial F_n at the break, positive in tension [N] (2D: N/m)
    real shear_force = 0;      ///< trial |F_T| at the break [N] (2D: N/m)
};

template <int D>
struct CheckpointAccess;  // io/checkpoint.cpp: saves and restores the private state below

template <int D>
class World {
public:
    WorldSettings<D> settings;
    ParticleStore<D> particles;
    std::vector<Material> materials;
    InteractionTable interactions;
    std::vector<Wall<D>> walls;
    std::vector<WallPrimitive<D>> primitives;  ///< all walls' primitives, in wall order
    ContactList<D> contacts;                   ///< particle-particle pairs, sorted by (i, j)
    ContactList<D> wall_contacts;              ///< particle-primitive pairs, sorted by (particle, primitive)
    std::vector<BondBreak<D>> broken_bonds;    ///< every bond break so far, in the order they happened
    std::vector<std::string> notices;          ///< warnings for the user (time step changes, forced steps)

    // ---- building the model -------------------------------------------------------------------------
    Index add_material(Material m);
    Index find_material(const std::string& name) const;  ///< -1 if unknown
    void set_interaction(Index a, Index b, const ContactParams& p) { interactions.set(a, b, p); }
    Index add_particle(const ParticleSpec<D>& spec);
    /// A wall from its primitives (their `wall` fields are set here). A chain of 2D segments is linked so
    /// that a particle at a shared vertex meets it once; `closed` also links the last segment to the first.
    Index add_wall(Wall<D> wall, std::vector<WallPrimitive<D>> prims, bool closed = false);
    Index add_plane(const std::string& name, const Vec<D>& point, const Vec<D>& normal, Index material);
    Index add_polyline(const std::string& name, const std::vector<Vec<D>>& points, bool closed, Index material);
    /// Bond every particle pair whose gap |x_j - x_i| - r_i - r_j is at most gap_tolerance [m], or whose
    /// distance is at most interaction_range (r_i + r_j) (the relative interaction range gamma >= 1 of
    /// Scholtes & Donze 2013; 1: touching only), and whose material pair has a bond strength. Each bond is
    /// installed stress-free (d0 = current distance). Returns the number of bonds made.
    long bond_touching_pairs(real gap_tolerance, real interaction_range = 1);
    /// Mean stress of the particle-pair forces in the present positions, sigma_m = -(1 / (D V)) sum F_n d over
    /// the bonded pairs (F_n = k_n (d - d0), Eq. 13) and the unbonded overlapping ones (F_n = -k_n overlap),
    /// compression positive [Pa] (2D: forces per metre over an area V in m^2). V: the specimen's area or volume.
    /// The residual stress of a freshly bonded specimen (zero when every overlapping pair is bonded).
    real pair_mean_stress(real volume) const;
    /// Bond these pairs explicitly, whatever their gap or material pair, each stress-free (d0 = current
    /// distance); a pair already in the contact list keeps its slot and becomes bonded. The pairs must be
    /// sorted by (i, j), with i < j < particle count and no pair twice (checked): one merge with the contact
    /// list, O(pairs + contacts). Returns the number of pairs bonded.
    long bond_pairs(const std::vector<std::pair<Index, Index>>& sorted_pairs);
    /// Bond one pair explicitly (stress-free at the current positions): bond_pairs of one pair, in either order.
    void add_bond(Index i, Index j);

    // ---- running ------------------------------------------------------------------------------------
    /// Check the model, build the contact list and fix the time step. Throws InputError when the model is
    /// inconsistent or the fixed time step is above the critical estimate (unless allowed).
    void prepare();
    /// Between steps, after a change of the contact stiffnesses or of the particles' constraints: the time step
    /// as prepare() sets it, from the critical estimate at the present contacts (automatic: time_step_safety x
    /// the estimate; fixed: checked against it). Throws InputError as prepare() does, changing nothing then.
    void reset_time_step();
    /// Between steps: particle p (an index) becomes free, fixed or pinned; fixed and pinned stop its centre
    /// (velocity 0) as add_particle does, fixed its rotation too. Call reset_time_step() after the changes.
    void set_constraint(Index p, Constraint c);
    /// One time step of the central-difference scheme, Eqs. (4)-(9).
    void step();
    void run(long steps) {
        for (long s = 0; s < steps; ++s) step();
    }

    real time() const { return time_; }
    long step_count() const { return step_; }
    real time_step() const { return dt_; }
    /// Critical time step estimate (10)-(11) from the current candidate contact pairs.
    real critical_time_step() const;

    // ---- observables (of the last step n: forces at x^n) --------------------------------------------
    /// sum 1/2 m v^(n-1/2).v^(n+1/2) + 1/2 I w^(n-1/2).w^(n+1/2): with U(x^n), exactly conserved by the scheme.
    real kinetic_energy() const;
    real elastic_energy() const;   ///< U(x^n): energy in all contact springs [J] (2D: J/m)
    long touching_contact_count() const;   ///< particle-particle pairs carrying force (bonded or compressed)
    long intact_bond_count() const;
    long broken_bond_count() const { return long(broken_bonds.size()); }
    std::vector<int> intact_bonds_per_particle() const;
    /// Contact point of particle pair k at the current positions.
    Vec<D> contact_point(std::size_t k) const;
    long neighbour_rebuilds() const { return rebuilds_; }
    /// 3D: groups of pair slots computed in SIMD lanes so far, and how many of them the lanes handed back to the
    /// scalar law (a bond breaking, an unbonded contact, ...): see contact/bonded_pairs_in_lanes.hpp.
    long pair_lane_groups() const { return lane_groups_; }
    long pair_lane_groups_handed_back() const { return lane_groups_handed_back_; }
    /// Per wall-contact slot k < wall_contacts.size(): |Delta u_t|, the length of the tangential displacement of
    /// the contact point relative to the wall in the last step [m], whether the contact stuck or slid (0 when the
    /// slot carried nothing): the sliding distance of Archard's wear law (engine/tool_wear.hpp).
    const std::vector<real>& wall_contact_slide() const { return wall_slide_; }
    /// Per particle: the confining pressure's force -p A_i of the last surface search [N] (2D: N/m); empty when off.
    const std::vector<Vec<D>>& confining_force() const { return confining_force_; }
    /// Wall-clock seconds spent in the surface searches so far (a measurement, not part of the state).
    double confining_search_seconds() const { return confining_search_seconds_; }

    // ---- numbering ----------------------------------------------------------------------------------
    /// Renumber the particles along the Z-order curve of their present positions (space_filling_curve.hpp), so
    /// that particles close in space have close indices and the contact list walks the particle arrays nearly
    /// in order. Every array the World keeps per particle, and every particle index it holds (contact lists,
    /// crack log), follows; the contact lists are sorted again, and particles.id keeps each particle's input
    /// number. Returns false, changing nothing, when the particles are already in curve order. Deterministic:
    /// the new order depends on the positions and the present order (of particles in one cell) only.
    bool renumber_along_curve();
    /// Renumber the particles in a given order: the particle at index order[k] becomes particle k (what
    /// renumber_along_curve does with the curve's order). Throws InputError unless order is a permutation.
    void reorder_particles(const std::vector<Index>& order);
    /// How many renumberings changed the order so far, and the last one's map: renumbering()[old] = new index.
    long renumber_count() const { return renumber_count_; }
    const std::vector<Index>& renumbering() const { return new_index_of_old_; }
    /// index_of_id()[id] = the present index of the particle with that input number.
    std::vector<Index> index_of_id() const;

private:
    friend struct CheckpointAccess<D>;
    void begin_step();
    void update_neighbour_list(bool force_rebuild = false);
    void compute_contact_forces();
    /// Slots [begin, end) by the reference law; returns how many bonds broke.
    long compute_pair_forces(const PairArrays<D>& arrays, std::size_t begin, std::size_t end);
    PairArrays<D> pair_arrays();  ///< the pointers of the pair loop
    /// Slot k of a pair whose model is not the brittle law (kOtherModel), by that model's law; returns 1 if it broke.
    long compute_model_pair_force(std::size_t k, const PairKinematics<D>& kin);
    long compute_model_pair_forces(std::size_t begin, std::size_t end);  ///< the other models' slots in [begin, end)
    void compute_wall_contact_forces();
    void compute_wall_contacts_of_particle(Index p);
    void collect_breakage_events();
    void gather_forces_per_wall();
    void apply_confining_pressure();
    void gather_and_integrate();
    template <bool kCouples>
    void gather_and_integrate_with(const GatherArrays<D>& arrays);
    GatherArrays<D> gather_arrays();  ///< the pointers of the gather and the integration
    void move_walls();

    void rebuild_adjacency();
    void compute_inverse_masses();
    void compute_clearances();
    bool contact_list_still_valid(real max_move, real max_wall_move) const;
    void check_time_step_after_rebuild();
    bool closest_point_on_primitive(Index prim, const Vec<D>& x, ClosestPoint<D>& cp) const;
    /// Centre-to-primitive distance of x, given its closest point cp on the primitive (signed for a plane).
    real primitive_distance(Index prim, const Vec<D>& x, const ClosestPoint<D>& cp) const;

    real dt_ = 0;
    real time_ = 0;
    long step_ = 0;
    bool prepared_ = false;
    real skin_ = 0;
    long rebuilds_ = 0;
    long renumber_count_ = 0;
    long last_renumber_step_ = 0;           ///< step of the last renumbering (or of the start)
    std::vector<Index> new_index_of_old_;   ///< the last renumbering
    CellGrid<D> grid_;
    std::vector<std::pair<Index, Index>> candidate_pairs_;
    std::vector<std::ptrdiff_t> slot_source_;  ///< the rebuild's map of new slots to old ones (update_neighbour_list)
    ContactList<D> scratch_;       ///< the particle-pair list being rebuilt (afterwards: the previous one)
    ContactList<D> wall_scratch_;  ///< the same for the wall pairs, so that each keeps a buffer of its own size
    std::vector<Vec<D>> position_at_build_;
    std::vector<std::array<Vec<D>, 3>> primitive_at_build_;
    /// Per particle, at the last rebuild: a lower bound on its gap to every particle (wall primitive) that is
    /// not in its list, never below the skin. Above the skin only for particles fast enough to matter
    /// (compute_clearances), so that a chip flying alone does not force a rebuild every few steps.
    std::vector<real> clearance_, wall_clearance_;
    // Pair adjacency, read off the list's order (sorted by (i, j) with i < j): particle p is i in one run of
    // slots, [pairs_as_i_start_[p], pairs_as_i_start_[p+1]), and j in the slots listed, ascending, in
    // pairs_as_j_[pairs_as_j_start_[p] .. pairs_as_j_start_[p+1]), all of them before its run as i (their i is
    // smaller). Wall pairs in wall_adjacency_.
    std::vector<Index> pairs_as_i_start_, pairs_as_j_start_, pairs_as_j_;
    std::vector<Index> wall_adjacency_start_, wall_adjacency_;
    std::vector<real> inverse_mass_, inverse_inertia_;  ///< 1/m, 1/I (prepare, checkpoint load)
    std::vector<Index> wall_particles_;  ///< the particles with at least one wall pair, ascending
    /// This step's geometry of one wall-contact slot (compute_wall_contact_forces): recomputed every step,
    /// never part of the saved state.
    struct WallTouch {
        Vec<D> point{};             ///< closest point of the primitive to the particle centre [m]
        Vec<D> normal{};            ///< unit vector from the centre towards the wall
        real distance = 0;          ///< centre to the wall [m] (signed for a plane)
        Feature feature = Feature::Face;
        bool active = false;        ///< touching, and the owner of its spot (shared vertices and edges)
    };
    std::vector<WallTouch> wall_touch_;  ///< per wall-contact slot
    std::vector<Spin<D>> wall_moment_;   ///< per wall-contact slot: its moment on the wall about the wall's reference point this step (0 when it carries nothing)
    std::vector<real> wall_slide_;       ///< per wall-contact slot: |Delta u_t| this step (wall_contact_slide)
    std::vector<Index> adjacency_fill_;                           ///< rebuild_adjacency's cursor per particle
    std::vector<std::pair<Vec<D>, real>> primitive_bound_;        ///< bounding sphere per primitive (plane: -1)
    mutable std::vector<PairSide> time_step_side_;                ///< critical_time_step's buffers
    mutable std::vector<int> time_step_z_;
    std::vector<std::uint8_t> break_mode_;   ///< per particle pair: BreakMode of this step
    std::vector<real> break_normal_force_, break_shear_force_;
    long breaks_this_step_ = 0;
    long lane_groups_ = 0, lane_groups_handed_back_ = 0;
    std::vector<real> kinetic_energy_h_;     ///< per particle, of the last step
    // The confining pressure (apply_confining_pressure): the surface search, the force it gives each particle,
    // and the rebuild it was found at.
    ExposedSurface<D> exposed_surface_;
    std::vector<Vec<D>> exposed_area_, confining_force_;
    std::vector<std::uint8_t> touches_wall_;
    long surface_rebuild_ = -1;
    double confining_search_seconds_ = 0;
};

extern template class World<2>;
extern template class World<3>;

}  // namespace rockdem
