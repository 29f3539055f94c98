// Materials and the contact parameters of each pair of materials (rock-rock, tool-rock, ...).
// Units are SI. In 2D everything is per metre of out-of-plane thickness: a stiffness k is (N/m)/m = Pa,
// a strength R is N/m, a force is N/m (the paper's k = 20 GPa, R_n = 0.1 MN/m). In 3D, k is N/m and R is N.
#pragma once

#include <cstdint>
#include <string>

#include "core/vec.hpp"

namespace rockdem {

struct Material {
    std::string name;
    real density = 2500.0;               ///< rho [kg/m^3]
    real translational_damping = 0.0;    ///< alpha^t of Eq. (16), in [0, 1)
    real rotational_damping = 0.0;       ///< alpha^r of Eq. (16), in [0, 1)
};

/// The parameters of one pair of materials: the elastic perfectly brittle contact of Eqs. (13)-(14), with Coulomb
/// friction once unbonded (the brittle model's parameters, contact/brittle.hpp). One spring per contact: k_n is
/// the stiffness of the contact itself, not of each particle in series.
struct ContactParams {
    real normal_stiffness = 0.0;       ///< k_n [N/m] (2D: Pa = N/m per m), Eq. (13)
    real shear_stiffness = 0.0;        ///< k_t [N/m] (2D: Pa), Eq. (13)
    real friction_coefficient = 0.0;   ///< mu, Coulomb friction of unbonded contacts
    real bond_tensile_strength = 0.0;  ///< R_n [N] (2D: N/m), Eq. (14)
    real bond_shear_strength = 0.0;    ///< R_t [N] (2D: N/m), Eq. (14)
    bool defined = false;              ///< set by InteractionTable::set
    /// The pair's contact model, its number in contact/contact_models.hpp (0: the paper's brittle law). A model
    /// other than the brittle law keeps its own parameters in InteractionTable::parameters<Model>; this row then
    /// holds its linear contact (k_n, k_t, mu) and no bond strengths.
    std::uint8_t model = 0;
};

}  // namespace rockdem
