// Small worlds for the exact-answer tests: one material "rock" (the defaults of VALIDATION.md section 1:
// rho = 2650 kg/m^3, k_n = k_t = 2e10, no damping, no gravity), one interaction, particles added by hand.
#pragma once

#include "engine/world.hpp"

namespace rockdem::test {

struct SmallWorldParams {
    real density = 2650.0;
    real normal_stiffness = 2e10;
    real shear_stiffness = 2e10;
    real friction_coefficient = 0.0;
    real bond_tensile_strength = 0.0;
    real bond_shear_strength = 0.0;
    real damping = 0.0;  ///< alpha^t = alpha^r
};

/// A world with material 0 "rock" and its rock-rock interaction (also used for walls of material 0).
template <int D>
World<D> small_world(const SmallWorldParams& p = {}) {
    World<D> w;
    Material m;
    m.name = "rock";
    m.density = p.density;
    m.translational_damping = p.damping;
    m.rotational_damping = p.damping;
    w.add_material(m);
    ContactParams c;
    c.normal_stiffness = p.normal_stiffness;
    c.shear_stiffness = p.shear_stiffness;
    c.friction_coefficient = p.friction_coefficient;
    c.bond_tensile_strength = p.bond_tensile_strength;
    c.bond_shear_strength = p.bond_shear_strength;
    w.set_interaction(0, 0, c);
    return w;
}

template <int D>
Index add_ball(World<D>& w, const Vec<D>& x, real radius, const Vec<D>& v = {}, Constraint c = Constraint::Free) {
    ParticleSpec<D> s;
    s.position = x;
    s.velocity = v;
    s.radius = radius;
    s.material = 0;
    s.constraint = c;
    return w.add_particle(s);
}

inline Vec2 v2(real x, real y) { return Vec2{{x, y}}; }
inline Vec3 v3(real x, real y, real z) { return Vec3{{x, y, z}}; }

}  // namespace rockdem::test
