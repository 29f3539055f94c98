// Sequential "drop and roll" deposition; see packing.hpp for what it is and what it gives.
#include "packing.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "neighbour/cell_grid.hpp"

namespace rockdem::bench {

namespace {

constexpr real kInf = std::numeric_limits<real>::infinity();
constexpr real kTwoPi = 2 * std::numbers::pi;
/// Gap tolerance of the geometric tests [m]: contacts are solved exactly, to rounding (~1e-16 m).
constexpr real kTouch = 1e-11;

/// splitmix64: a fixed, portable generator (std:: distributions are implementation-defined).
struct Rng {
    std::uint64_t s;
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    real uniform() { return real(next() >> 11) * 0x1.0p-53; }  ///< in [0, 1)
};

Vec3 v3(real x, real y, real z) { return Vec3{{x, y, z}}; }
Vec3 unit(const Vec3& a) { return a / norm(a); }
real mod2pi(real a) {
    a = std::fmod(a, kTwoPi);
    return a < 0 ? a + kTwoPi : a;
}

/// A circular arc the centre of the moving particle follows: x(psi) = m + rho (cos psi e1 + sin psi e2),
/// psi from 0 (the current position) to psi_end.
struct Path {
    Vec3 m{};
    real rho = 0;
    Vec3 e1{}, e2{};
    real psi_end = 0;
    Vec3 at(real psi) const { return m + rho * (std::cos(psi) * e1 + std::sin(psi) * e2); }
};

/// First psi >= 0 at which A cos psi + B sin psi - K turns positive (the moving particle starts to
/// overlap an obstacle), or infinity. At psi = 0 the value is A - K <= ~0 (no overlap now).
real first_entry(real A, real B, real K) {
    const real amp = std::hypot(A, B);
    if (amp <= K) return kInf;                 // never reaches it (or only grazes it)
    if (K < -amp) return 0;                    // overlapping everywhere: blocked
    const real g0 = A - K;
    if (g0 > kTouch) return 0;                 // overlapping now: blocked (not expected)
    const real phi = std::atan2(B, A), delta = std::acos(K / amp);  // overlap on (phi - delta, phi + delta)
    if (g0 > -kTouch) {                        // touching now
        if (B > 0) return 0;                   // moving into it: blocked at once
        const real s = mod2pi(phi - delta);    // moving away: the next entry, one turn on
        return s < 1e-9 ? kInf : s;
    }
    return mod2pi(phi - delta);
}

class Depositor {
public:
    explicit Depositor(const PackingSpec& s) : spec_(s), dim_(s.dim), v_(s.dim - 1) {
        if (dim_ != 2 && dim_ != 3) throw std::invalid_argument("packing dim must be 2 or 3");
        if (!(s.r_min > 0 && s.r_max >= s.r_min)) throw std::invalid_argument("packing radii");
        cell_ = 2 * s.r_max;
        nh_ = std::max(1, int(std::floor(s.width / cell_)));
        cell_h_ = s.width / nh_;
        if (nh_ < 7) throw std::invalid_argument("packing width must be at least 7 cells of 2 r_max");
        nv_ = int(std::floor(s.height / cell_)) + 2;
        cells_.resize(std::size_t(nv_) * nh_ * (dim_ == 3 ? nh_ : 1));
        rng_.s = s.seed;
    }

    Packing run() {
        Packing out;
        out.dim = dim_;
        out.width = spec_.width;
        out.height = spec_.height;
        long consecutive = 0;
        const real mean_size = dim_ == 2 ? std::numbers::pi * 1.6 * spec_.r_max * spec_.r_max
                                         : 4.19 * spec_.r_max * spec_.r_max * spec_.r_max;
        const real room = std::pow(spec_.width, dim_ - 1) * spec_.height;
        const long max_drops = long(20 * room / mean_size) + 1000;
        while (consecutive < spec_.max_consecutive_rejects && out.drops < max_drops) {
            const real rad = spec_.r_min + (spec_.r_max - spec_.r_min) * rng_.uniform();
            Vec3 p = v3(spec_.width * rng_.uniform(), 0, 0);
            if (dim_ == 3) p[1] = spec_.width * rng_.uniform();
            p[v_] = max_top_ + rad + cell_;
            ++out.drops;
            const Outcome o = settle(p, rad);
            if (o == Outcome::Stuck) {
                ++out.rejected_stuck, ++consecutive;
                continue;
            }
            if (p[v_] + rad > spec_.height) {
                ++out.rejected_high, ++consecutive;
                continue;
            }
            if (o == Outcome::Odd) ++out.odd_rests;
            consecutive = 0;
            insert(p, rad);
        }
        out.centre = x_;
        out.radius = r_;
        return out;
    }

private:
    enum class Outcome { Rest, Odd, Stuck };
    /// A particle the moving one touches: its index (-1: the floor) and its periodic image nearest to it.
    struct Support {
        Index idx = -1;
        Vec3 x{};
    };

    const PackingSpec spec_;
    const int dim_, v_;
    real cell_ = 0, cell_h_ = 0;
    int nh_ = 0, nv_ = 0;
    std::vector<std::vector<Index>> cells_;
    std::vector<Vec3> x_;
    std::vector<real> r_;
    real max_top_ = 0;
    Rng rng_{};

    Vec3 up() const { Vec3 u{}; u[v_] = 1; return u; }
    int wrap(int c) const { return ((c % nh_) + nh_) % nh_; }
    int level_of(real z) const { return std::clamp(int(std::floor(z / cell_)), 0, nv_ - 1); }
    std::size_t cell_index(int cx, int cy, int level) const {
        return dim_ == 2 ? std::size_t(level) * nh_ + cx : (std::size_t(level) * nh_ + cy) * nh_ + cx;
    }
    /// Image of particle b nearest to q (shifted by whole periods horizontally).
    Vec3 image(Index b, const Vec3& q) const {
        Vec3 y = x_[b];
        for (int k = 0; k < dim_ - 1; ++k) y[k] -= spec_.width * std::round((y[k] - q[k]) / spec_.width);
        return y;
    }
    void insert(Vec3 p, real rad) {
        for (int k = 0; k < dim_ - 1; ++k) p[k] = wrap_coordinate(p[k]);
        const Index id = Index(x_.size());
        x_.push_back(p);
        r_.push_back(rad);
        const int cx = wrap(int(std::floor(p[0] / cell_h_)));
        const int cy = dim_ == 3 ? wrap(int(std::floor(p[1] / cell_h_))) : 0;
        cells_[cell_index(cx, cy, level_of(p[v_]))].push_back(id);
        max_top_ = std::max(max_top_, p[v_] + rad);
    }
    real wrap_coordinate(real a) const {  // into [0, width)
        a = std::fmod(a, spec_.width);
        if (a < 0) a += spec_.width;
        return a >= spec_.width ? 0 : a;
    }

    /// Calls f(index, image) for every particle within `reach` (horizontally by cells) of q, with its centre
    /// level in [level_lo, level_hi].
    template <class F>
    void for_each_in_levels(const Vec3& q, real reach, int level_lo, int level_hi, F&& f) const {
        const int k = int(std::ceil(reach / cell_h_));
        const int cx0 = int(std::floor(q[0] / cell_h_)), cy0 = dim_ == 3 ? int(std::floor(q[1] / cell_h_)) : 0;
        const int ky = dim_ == 3 ? k : 0;
        for (int level = level_hi; level >= level_lo; --level)
            for (int dy = -ky; dy <= ky; ++dy)
                for (int dx = -k; dx <= k; ++dx)
                    for (Index b : cells_[cell_index(wrap(cx0 + dx), dim_ == 3 ? wrap(cy0 + dy) : 0, level)])
                        f(b, image(b, q));
    }
    template <class F>
    void for_each_near(const Vec3& q, real reach, F&& f) const {
        for_each_in_levels(q, reach, level_of(q[v_] - reach), level_of(q[v_] + reach), f);
    }

    /// Fall vertically from p to the first contact; returns the support (idx -1: the floor).
    Support fall(Vec3& p, real rad, Index exclude) const {
        Support hit;
        real best = rad;  // resting on the floor
        const real reach = rad + spec_.r_max;
        const int top_level = level_of(p[v_]);
        const int k = int(std::ceil(reach / cell_h_));
        const int cx0 = int(std::floor(p[0] / cell_h_)), cy0 = dim_ == 3 ? int(std::floor(p[1] / cell_h_)) : 0;
        const int ky = dim_ == 3 ? k : 0;
        for (int level = top_level; level >= 0; --level) {
            if ((level + 1) * cell_ + reach < best) break;  // nothing lower can be hit first
            for (int dy = -ky; dy <= ky; ++dy)
                for (int dx = -k; dx <= k; ++dx)
                    for (Index b : cells_[cell_index(wrap(cx0 + dx), dim_ == 3 ? wrap(cy0 + dy) : 0, level)]) {
                        if (b == exclude) continue;
                        const Vec3 y = image(b, p);
                        Vec3 h = y - p;
                        h[v_] = 0;
                        const real c = rad + r_[b];
                        const real h2 = norm2(h);
                        if (h2 >= c * c) continue;
                        const real z = y[v_] + std::sqrt(c * c - h2);
                        if (z > p[v_] + kTouch) continue;  // b is above p: not on the way down
                        if (z > best) best = z, hit.idx = b, hit.x = y;
                    }
        }
        p[v_] = std::min(p[v_], best);
        return hit;
    }

    /// First obstacle met along the path (idx -1 with finite psi: the floor); psi = infinity: none.
    std::pair<real, Support> first_hit(const Path& path, real rad, Index skip1, Index skip2) const {
        real best = kInf;
        Support s;
        // Floor: the centre height m_v + rho (cos e1_v + sin e2_v) must stay >= rad.
        const real floor_psi = first_entry(-path.e1[v_], -path.e2[v_], (path.m[v_] - rad) / path.rho);
        if (floor_psi < best) best = floor_psi, s.idx = -1;
        for_each_near(path.m, path.rho + rad + spec_.r_max, [&](Index b, const Vec3& y) {
            if (b == skip1 || b == skip2) return;
            const Vec3 d = y - path.m;
            const real c = rad + r_[b];
            const real d2 = norm2(d);
            if (d2 >= (path.rho + c) * (path.rho + c)) return;
            const real psi = first_entry(dot(d, path.e1), dot(d, path.e2),
                                         (d2 + path.rho * path.rho - c * c) / (2 * path.rho));
            if (psi < best) best = psi, s.idx = b, s.x = y;
        });
        return {best, s};
    }

    /// Contact forces (up to a factor) that hold the particle at p against gravity from the given
    /// supports, in the space the normals span: up = sum lambda_k n_k (least squares for 2 supports in 3D).
    std::array<real, 3> support_forces(const Vec3& p, const Support* s, int count, bool& degenerate) const {
        std::array<Vec3, 3> n{};
        for (int k = 0; k < count; ++k) n[k] = unit(p - s[k].x);
        const Vec3 u = up();
        std::array<real, 3> lam{0, 0, 0};
        degenerate = false;
        if (count == 2) {
            const real c = dot(n[0], n[1]), det = 1 - c * c;
            if (det < 1e-12) { degenerate = true; return lam; }
            const real a = dot(n[0], u), b = dot(n[1], u);
            lam[0] = (a - c * b) / det, lam[1] = (b - c * a) / det;
        } else {
            const real det = dot(n[0], cross(n[1], n[2]));
            if (std::abs(det) < 1e-12) { degenerate = true; return lam; }
            lam[0] = dot(u, cross(n[1], n[2])) / det;
            lam[1] = dot(n[0], cross(u, n[2])) / det;
            lam[2] = dot(n[0], cross(n[1], u)) / det;
        }
        return lam;
    }

    Path path_on_one(const Support& a, const Vec3& p, real rad) {
        Path path;
        path.m = a.x;
        path.rho = rad + r_[a.idx];
        path.e1 = unit(p - a.x);
        Vec3 e2 = -1.0 * up() - dot(-1.0 * up(), path.e1) * path.e1;
        if (norm(e2) < 1e-9) {  // exactly on top: roll off in a random direction
            if (dim_ == 2)
                e2 = v3(rng_.uniform() < 0.5 ? -1.0 : 1.0, 0, 0);
            else {
                const real t = kTwoPi * rng_.uniform();
                e2 = v3(std::cos(t), std::sin(t), 0);
            }
        }
        path.e2 = unit(e2);
        path.psi_end = std::atan2(path.e1[v_], -path.e2[v_]);  // the equator of a
        return path;
    }

    /// Moves p from where it is first dropped to rest.
    Outcome settle(Vec3& p, real rad) {
        enum class Phase { Fall, One, Two };
        Phase phase = Phase::Fall;
        Support s[3];
        Index exclude = -1;
        for (int move = 0; move < 200; ++move) {
            switch (phase) {
                case Phase::Fall: {
                    s[0] = fall(p, rad, exclude);
                    if (s[0].idx < 0) return Outcome::Rest;  // on the floor
                    phase = Phase::One;
                    break;
                }
                case Phase::One: {
                    s[0].x = image(s[0].idx, p);
                    const Path path = path_on_one(s[0], p, rad);
                    if (path.psi_end <= 0) { exclude = s[0].idx, phase = Phase::Fall; break; }
                    const auto [psi, hit] = first_hit(path, rad, s[0].idx, -1);
                    if (psi > path.psi_end) {  // rolled off at the equator: fall again
                        p = path.at(path.psi_end);
                        exclude = s[0].idx, phase = Phase::Fall;
                        break;
                    }
                    p = path.at(psi);
                    if (hit.idx < 0) return Outcome::Rest;  // on the floor
                    s[1] = hit;
                    if (dim_ == 3) { phase = Phase::Two; break; }
                    bool degenerate = false;
                    const auto lam = support_forces(p, s, 2, degenerate);
                    if (degenerate) return Outcome::Odd;
                    if (lam[0] >= 0 && lam[1] >= 0) return Outcome::Rest;
                    if (lam[0] < 0) { s[0] = s[1]; break; }  // leaves the first: roll on the second
                    return Outcome::Odd;                     // held against the obstacle it rolled into
                }
                case Phase::Two: {
                    s[0].x = image(s[0].idx, p), s[1].x = image(s[1].idx, p);
                    bool degenerate = false;
                    auto lam = support_forces(p, s, 2, degenerate);
                    if (degenerate) return Outcome::Odd;
                    if (lam[0] < 0 || lam[1] < 0) {  // leaves one of the two
                        if (lam[0] < 0) s[0] = s[1];
                        phase = Phase::One;
                        break;
                    }
                    const Vec3 d = s[1].x - s[0].x;
                    const real L = norm(d);
                    const Vec3 n = d / L;
                    const real ra = rad + r_[s[0].idx], rb = rad + r_[s[1].idx];
                    const real t = (ra * ra - rb * rb + L * L) / (2 * L);
                    Path path;
                    path.m = s[0].x + t * n;
                    path.rho = std::sqrt(std::max(0.0, ra * ra - t * t));
                    Vec3 e1 = p - path.m;
                    e1 = e1 - dot(e1, n) * n;
                    if (path.rho <= 0 || norm(e1) == 0) return Outcome::Odd;
                    path.e1 = unit(e1);
                    path.e2 = cross(n, path.e1);
                    if (path.e2[v_] > 0) path.e2 = -1.0 * path.e2;
                    if (path.e2[v_] > -1e-12) return Outcome::Rest;  // at the lowest point, forces >= 0
                    path.psi_end = std::atan2(-path.e2[v_], -path.e1[v_]);  // the lowest point of the circle
                    const auto [psi, hit] = first_hit(path, rad, s[0].idx, s[1].idx);
                    const real stop = std::min(psi, path.psi_end);
                    // Does it leave one of the two on the way? (sampled; any point of the arc is a valid,
                    // non-overlapping position touching both.)
                    constexpr int kSamples = 32;
                    bool released = false;
                    for (int q = 1; q <= kSamples && !released; ++q) {
                        const Vec3 pq = path.at(stop * q / kSamples);
                        lam = support_forces(pq, s, 2, degenerate);
                        if (!degenerate && (lam[0] < 0 || lam[1] < 0)) {
                            p = pq;
                            if (lam[0] < 0) s[0] = s[1];
                            phase = Phase::One;
                            released = true;
                        }
                    }
                    if (released) break;
                    p = path.at(stop);
                    if (psi > path.psi_end) return Outcome::Rest;  // cradled at the lowest point by the two
                    if (hit.idx < 0) return Outcome::Rest;         // on the floor
                    s[2] = hit;
                    lam = support_forces(p, s, 3, degenerate);
                    if (degenerate) return Outcome::Odd;
                    int worst = 0;
                    for (int k = 1; k < 3; ++k)
                        if (lam[k] < lam[worst]) worst = k;
                    if (lam[worst] >= 0) return Outcome::Rest;  // on three supports
                    if (worst == 2) return Outcome::Odd;         // held against the obstacle it rolled into
                    s[worst] = s[2];                             // roll on the other two
                    break;
                }
            }
        }
        return Outcome::Stuck;
    }
};

}  // namespace

Packing deposit(const PackingSpec& spec) {
    const auto t0 = std::chrono::steady_clock::now();
    Depositor d(spec);
    Packing p = d.run();
    p.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return p;
}

namespace {
template <int D>
PackingStats stats_in(const Packing& pk, real tol) {
    PackingStats st;
    const std::size_t n = pk.centre.size();
    st.n = long(n);
    std::vector<Vec<D>> x(n);
    for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < D; ++c) x[k][c] = pk.centre[k][c];
    st.bottom = kInf, st.top = -kInf;
    real size = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const real r = pk.radius[k];
        st.bottom = std::min(st.bottom, x[k][D - 1] - r);
        st.top = std::max(st.top, x[k][D - 1] + r);
        size += D == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
    st.solid_fraction = size / (std::pow(pk.width, D - 1) * (st.top - st.bottom));
    // The engine's own grid, as the World uses it: pairs with |x_j - x_i| < r_i + r_j + tol.
    CellGrid<D> grid;
    std::vector<std::pair<Index, Index>> pairs;
    grid.find_pairs(x, pk.radius, tol, pairs);
    std::vector<int> z(n, 0);
    for (auto [a, b] : pairs) {
        const real gap = norm(x[b] - x[a]) - pk.radius[a] - pk.radius[b];
        st.max_overlap = std::max(st.max_overlap, -gap);
        if (gap <= tol) ++st.pairs_within_tolerance, ++z[a], ++z[b];
    }
    long rattlers = 0;
    for (int c : z) rattlers += c < 2 ? 1 : 0;
    st.bonds_per_particle = n ? 2.0 * real(st.pairs_within_tolerance) / real(n) : 0;
    st.rattler_fraction = n ? real(rattlers) / real(n) : 0;
    return st;
}
}  // namespace

PackingStats packing_stats(const Packing& p, real gap_tolerance) {
    return p.dim == 2 ? stats_in<2>(p, gap_tolerance) : stats_in<3>(p, gap_tolerance);
}

}  // namespace rockdem::bench
