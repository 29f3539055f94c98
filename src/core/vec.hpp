// Small fixed-size vectors for 2D discs and 3D spheres: Vec<D> and the spin type Spin<D>
// (angular velocity, torque, rotation: a scalar about z in 2D, a vector in 3D).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace rockdem {

using real = double;
using Index = std::int32_t;

template <int D>
struct Vec {
    static_assert(D == 2 || D == 3, "rockdem works in 2D (discs) and 3D (spheres)");
    std::array<real, D> c{};

    constexpr real& operator[](int k) { return c[k]; }
    constexpr real operator[](int k) const { return c[k]; }

    constexpr Vec& operator+=(const Vec& b) {
        for (int k = 0; k < D; ++k) c[k] += b.c[k];
        return *this;
    }
    constexpr Vec& operator-=(const Vec& b) {
        for (int k = 0; k < D; ++k) c[k] -= b.c[k];
        return *this;
    }
    constexpr Vec& operator*=(real s) {
        for (int k = 0; k < D; ++k) c[k] *= s;
        return *this;
    }
    friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
    friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
    friend constexpr Vec operator*(Vec a, real s) { return a *= s; }
    friend constexpr Vec operator*(real s, Vec a) { return a *= s; }
    friend constexpr Vec operator/(Vec a, real s) { return a *= (1.0 / s); }
    friend constexpr Vec operator-(Vec a) { return a *= -1.0; }
    friend constexpr bool operator==(const Vec&, const Vec&) = default;
};

using Vec2 = Vec<2>;
using Vec3 = Vec<3>;

template <int D>
constexpr real dot(const Vec<D>& a, const Vec<D>& b) {
    real s = a[0] * b[0];  // not 0 + a_0 b_0: the compiler must keep that addition (it turns -0 into +0)
    for (int k = 1; k < D; ++k) s += a[k] * b[k];
    return s;
}
template <int D>
inline real norm(const Vec<D>& a) {
    return std::sqrt(dot(a, a));
}
template <int D>
constexpr real norm2(const Vec<D>& a) {
    return dot(a, a);
}

/// Angular quantities: scalar (about the out-of-plane axis) in 2D, vector in 3D.
template <int D>
using Spin = std::conditional_t<D == 2, real, Vec3>;

/// The tangential quantities of a contact (its spring u_t, the spring's increment, the shear force F_T): in 2D
/// the contact plane is a line, so they are signed lengths along the pair's tangent t = (-n_y, n_x); in 3D,
/// vectors in the contact plane.
template <int D>
using Tangential = std::conditional_t<D == 2, real, Vec3>;

inline real norm(real a) { return std::abs(a); }
inline real norm2(real a) { return a * a; }
inline real dot(real a, real b) { return a * b; }

// Cross products. In 2D, a x b of two in-plane vectors is the scalar z-component, and
// w x r of a spin (along z) and an in-plane vector is in-plane.
constexpr real cross(const Vec2& a, const Vec2& b) { return a[0] * b[1] - a[1] * b[0]; }
constexpr Vec2 cross(real w, const Vec2& r) { return Vec2{{-w * r[1], w * r[0]}}; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
    return Vec3{{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

template <int D>
constexpr Spin<D> zero_spin() {
    return Spin<D>{};
}

}  // namespace rockdem
