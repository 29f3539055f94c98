// P16 (VALIDATION.md section 1): the neighbour search equals brute force, 2D and 3D, with moving walls.
// (1) CellGrid::find_pairs gives exactly the pair list of brute_force_pairs on random polydisperse sets:
//     uniform, clustered, scattered, with a far outlier, on a lattice with exact ties, and degenerate sets.
// (2) The World's Verlet contact list, step after step while walls move into a packing, contains every pair
//     and every particle-wall pair that touches, and computes a force for exactly those pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <fmt/format.h>

#include "support/world_builder.hpp"

namespace rockdem::test {
namespace {

using Pairs = std::vector<std::pair<Index, Index>>;

template <int D>
struct Cloud {
    std::vector<Vec<D>> x;
    std::vector<real> r;
};

template <int D>
void expect_grid_equals_brute_force(const Cloud<D>& c, real skin, const char* what, CellGrid<D>& grid) {
    Pairs fast, slow;
    grid.find_pairs(c.x, c.r, skin, fast);
    brute_force_pairs<D>(c.x, c.r, skin, slow);
    EXPECT_TRUE(std::is_sorted(fast.begin(), fast.end())) << what;
    ASSERT_EQ(fast.size(), slow.size()) << what << ", skin " << skin;
    EXPECT_TRUE(fast == slow) << what << ", skin " << skin;
    for (auto [i, j] : fast) ASSERT_LT(i, j);
}

template <int D>
void expect_grid_equals_brute_force(const Cloud<D>& c, const char* what) {
    CellGrid<D> grid;
    const real rmin = *std::min_element(c.r.begin(), c.r.end());
    for (real skin : {0.0, 0.1 * rmin, rmin, 5 * rmin}) expect_grid_equals_brute_force(c, skin, what, grid);
}

template <int D>
Vec<D> random_point(std::mt19937_64& rng, real lo, real hi) {
    std::uniform_real_distribution<real> u(lo, hi);
    Vec<D> p;
    for (int k = 0; k < D; ++k) p[k] = u(rng);
    return p;
}

/// n particles, radii uniform in [1, 1.5] mm, centres uniform in a cube of side `box` [m].
template <int D>
Cloud<D> uniform_cloud(int n, real box, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<real> radius(1e-3, 1.5e-3);
    Cloud<D> c;
    for (int k = 0; k < n; ++k) c.x.push_back(random_point<D>(rng, 0, box)), c.r.push_back(radius(rng));
    return c;
}

/// Gaussian clusters, a sparse scatter, and one particle far away (1 km): the grid's bounding box is then
/// mostly empty and its cells get widened.
template <int D>
Cloud<D> clustered_cloud(unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<real> radius(0.5e-3, 2e-3);
    std::normal_distribution<real> spread(0, 3e-3);
    Cloud<D> c;
    for (int cluster = 0; cluster < 6; ++cluster) {
        const Vec<D> centre = random_point<D>(rng, -0.1, 0.1);
        for (int k = 0; k < 150; ++k) {
            Vec<D> p = centre;
            for (int a = 0; a < D; ++a) p[a] += spread(rng);
            c.x.push_back(p), c.r.push_back(radius(rng));
        }
    }
    for (int k = 0; k < 100; ++k) c.x.push_back(random_point<D>(rng, -0.5, 0.5)), c.r.push_back(radius(rng));
    Vec<D> far{};
    far[0] = 1e3;
    far[D - 1] = -7e2;
    c.x.insert(c.x.begin() + 37, far), c.r.insert(c.r.begin() + 37, 1e-3);
    // A close neighbour of the outlier, so that the far cell also holds a pair.
    Vec<D> near_far = far;
    near_far[0] += 1.9e-3;
    c.x.push_back(near_far), c.r.push_back(1e-3);
    return c;
}

TEST(CellGrid, EqualsBruteForceUniform2D) {
    for (unsigned seed : {1u, 2u, 3u}) {
        expect_grid_equals_brute_force(uniform_cloud<2>(1500, 0.09, seed), "uniform 2D dense");
        expect_grid_equals_brute_force(uniform_cloud<2>(400, 1.0, seed), "uniform 2D sparse");
    }
}

TEST(CellGrid, EqualsBruteForceUniform3D) {
    for (unsigned seed : {1u, 2u, 3u}) {
        expect_grid_equals_brute_force(uniform_cloud<3>(1500, 0.03, seed), "uniform 3D dense");
        expect_grid_equals_brute_force(uniform_cloud<3>(400, 0.5, seed), "uniform 3D sparse");
    }
}

TEST(CellGrid, EqualsBruteForceClusteredWithFarOutlier) {
    for (unsigned seed : {11u, 12u}) {
        const Cloud<2> c2 = clustered_cloud<2>(seed);
        const Cloud<3> c3 = clustered_cloud<3>(seed);
        expect_grid_equals_brute_force(c2, "clustered 2D");
        expect_grid_equals_brute_force(c3, "clustered 3D");
        // The outlier pair is found (indices 37 and the last one).
        Pairs pairs;
        CellGrid<2> grid;
        grid.find_pairs(c2.x, c2.r, 0.0, pairs);
        EXPECT_NE(std::find(pairs.begin(), pairs.end(), std::pair<Index, Index>{37, Index(c2.x.size() - 1)}), pairs.end());
    }
}

TEST(CellGrid, EqualsBruteForceWithOneHugeParticle) {
    // Size ratio 50: the cell is set by the largest particle.
    for (unsigned seed : {5u, 6u}) {
        Cloud<2> c2 = uniform_cloud<2>(800, 0.08, seed);
        c2.x[10] = v2(0.04, 0.04), c2.r[10] = 0.05;
        expect_grid_equals_brute_force(c2, "huge particle 2D");
        Cloud<3> c3 = uniform_cloud<3>(800, 0.03, seed);
        c3.x[799] = v3(0.015, 0.0, 0.015), c3.r[799] = 0.02;
        expect_grid_equals_brute_force(c3, "huge particle 3D");
    }
}

TEST(CellGrid, ExactTiesOnALatticeAreTreatedAlike) {
    // A square lattice of touching equal discs (gap exactly 0 with skin 0: not a candidate, strict <) and a
    // skin equal to the lattice's diagonal gap: both searches take the same strict decision for every pair.
    Cloud<2> c;
    for (int a = 0; a < 30; ++a)
        for (int b = 0; b < 30; ++b) c.x.push_back(v2(a * 2e-3, b * 2e-3)), c.r.push_back(1e-3);
    Pairs pairs;
    CellGrid<2> grid;
    grid.find_pairs(c.x, c.r, 0.0, pairs);
    expect_grid_equals_brute_force(c, 0.0, "square lattice, no skin", grid);
    expect_grid_equals_brute_force(c, 1e-9, "square lattice, 1 nm skin", grid);
    grid.find_pairs(c.x, c.r, 1e-9, pairs);
    EXPECT_EQ(pairs.size(), 2u * 30 * 29);  // the edge neighbours only
    expect_grid_equals_brute_force(c, 2e-3 * std::sqrt(2.0) - 2e-3 + 1e-9, "square lattice, diagonal skin", grid);
    grid.find_pairs(c.x, c.r, 2e-3 * std::sqrt(2.0) - 2e-3 + 1e-9, pairs);
    EXPECT_EQ(pairs.size(), 2u * 30 * 29 + 2u * 29 * 29);  // and the diagonals
    // 3D simple cubic.
    Cloud<3> c3;
    for (int a = 0; a < 10; ++a)
        for (int b = 0; b < 10; ++b)
            for (int d = 0; d < 10; ++d) c3.x.push_back(v3(a * 2e-3, b * 2e-3, d * 2e-3)), c3.r.push_back(1e-3);
    CellGrid<3> grid3;
    expect_grid_equals_brute_force(c3, 1e-9, "cubic lattice", grid3);
    grid3.find_pairs(c3.x, c3.r, 1e-9, pairs);
    EXPECT_EQ(pairs.size(), 3u * 10 * 10 * 9);
}

TEST(CellGrid, DegenerateSets) {
    CellGrid<2> grid;
    Pairs pairs{{0, 1}};
    Cloud<2> c;
    grid.find_pairs(c.x, c.r, 0.0, pairs);
    EXPECT_TRUE(pairs.empty());  // no particles: the output is cleared
    c.x.push_back(v2(0, 0)), c.r.push_back(1e-3);
    grid.find_pairs(c.x, c.r, 0.0, pairs);
    EXPECT_TRUE(pairs.empty());
    // Coincident particles, and particles on one line (zero extent along y).
    for (int k = 0; k < 5; ++k) c.x.push_back(v2(0, 0)), c.r.push_back(1e-3);
    for (int k = 0; k < 200; ++k) c.x.push_back(v2(k * 1.7e-3, 0)), c.r.push_back(1e-3);
    expect_grid_equals_brute_force(c, "coincident and collinear 2D");
    Cloud<3> c3;
    for (int k = 0; k < 300; ++k) c3.x.push_back(v3(k * 1.9e-3, 0.5, -0.25)), c3.r.push_back(1e-3);
    c3.x.push_back(v3(0, 0.5, -0.25)), c3.r.push_back(2e-3);
    expect_grid_equals_brute_force(c3, "collinear 3D");
    // The same grid object reused on a smaller set keeps no stale state.
    CellGrid<3> grid3;
    const Cloud<3> big = uniform_cloud<3>(1000, 0.03, 9), small = uniform_cloud<3>(50, 0.01, 10);
    expect_grid_equals_brute_force(big, 1e-4, "reuse: big", grid3);
    expect_grid_equals_brute_force(small, 1e-4, "reuse: small", grid3);
    expect_grid_equals_brute_force(big, 0.0, "reuse: big again", grid3);
}

// ---- The World's contact list with moving walls -----------------------------------------------------

/// Every step: with the positions x^n the step used (saved before it), the pairs that touch by brute force
/// (|x_j - x_i| < r_i + r_j) are exactly the pairs the step computed a compressive force for, and each
/// particle touching a plane has exactly one touching contact with it.
template <int D>
void check_step_against_brute_force(World<D>& w, long step, long& touching_pairs_seen, long& wall_touches_seen) {
    const auto x = w.particles.position;
    const auto prims = w.primitives;
    w.step();
    const auto& r = w.particles.radius;
    const Index n = w.particles.size();
    std::vector<std::pair<Index, Index>> expected, got;
    for (Index i = 0; i < n; ++i)
        for (Index j = i + 1; j < n; ++j)
            if (norm(x[j] - x[i]) < r[i] + r[j]) expected.emplace_back(i, j);
    for (std::size_t k = 0; k < w.contacts.size(); ++k)
        if (w.contacts.touching(k)) {
            got.emplace_back(w.contacts.i[k], w.contacts.j[k]);
            ASSERT_LT(w.contacts.normal_force[k], 0.0);
        }
    ASSERT_EQ(got, expected) << "particle pairs at step " << step;
    touching_pairs_seen += long(expected.size());

    // Planes: touching iff the signed distance is below the radius.
    std::vector<std::pair<Index, Index>> expected_wall, got_wall;
    for (Index p = 0; p < n; ++p)
        for (Index q = 0; q < Index(prims.size()); ++q) {
            if (prims[q].kind != PrimitiveKind::Plane) continue;
            const real distance = dot(x[p] - prims[q].vertex[0], prims[q].normal);
            if (distance < r[p]) expected_wall.emplace_back(p, q);
        }
    for (std::size_t k = 0; k < w.wall_contacts.size(); ++k)
        if (w.wall_contacts.touching(k) && prims[w.wall_contacts.j[k]].kind == PrimitiveKind::Plane)
            got_wall.emplace_back(w.wall_contacts.i[k], w.wall_contacts.j[k]);
    ASSERT_EQ(got_wall, expected_wall) << "particle-plane pairs at step " << step;
    wall_touches_seen += long(expected_wall.size());
    // Convex polygons (2D): a particle outside at distance d_min < r from the polygon has exactly one touching
    // contact with it, whatever feature is closest, and its force is k_n (r - d_min).
    if constexpr (D == 2) {
        const real kn = w.interactions.get(0, 0).normal_stiffness;
        for (std::size_t wall = 0; wall < w.walls.size(); ++wall) {
            const auto& wl = w.walls[wall];
            if (prims[wl.first_primitive].kind != PrimitiveKind::Segment) continue;
            for (Index p = 0; p < n; ++p) {
                real d_min = 1e300;
                for (Index q = wl.first_primitive; q < wl.first_primitive + wl.primitive_count; ++q)
                    d_min = std::min(d_min, norm(closest_point_on_segment<2>(x[p], prims[q].vertex[0], prims[q].vertex[1]).point - x[p]));
                long touching = 0;
                real fn = 0;
                for (std::size_t k = 0; k < w.wall_contacts.size(); ++k)
                    if (w.wall_contacts.i[k] == p && prims[w.wall_contacts.j[k]].wall == Index(wall) && w.wall_contacts.touching(k))
                        ++touching, fn = w.wall_contacts.normal_force[k];
                ASSERT_EQ(touching, d_min < r[p] ? 1 : 0) << "particle " << p << " and polygon " << wl.name << " at step " << step;
                if (touching) {
                    ASSERT_NEAR(fn, -kn * (r[p] - d_min), 1e-9 * kn * r[p]) << "particle " << p << " at step " << step;
                    ++wall_touches_seen;
                }
            }
        }
    }
}

/// A box of planes with a loose random packing in it; the top plane moves down into the packing and the
/// right one moves in, compressing it. D = 2 or 3 (the box is a cube in 3D).
template <int D>
void moving_walls_test(int per_side, long steps, real stiffness, real top_speed, long& rebuilds, long& pair_touches,
                       long& wall_touches, bool polygon_tool = false) {
    SmallWorldParams prm;
    prm.friction_coefficient = 0.5;
    prm.normal_stiffness = prm.shear_stiffness = stiffness;
    World<D> w = small_world<D>(prm);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<real> radius(1e-3, 1.3e-3), jitter(-0.045e-3, 0.045e-3), speed(-0.5, 0.5);
    const real spacing = 2.7e-3, side = per_side * spacing;
    std::array<int, 3> idx{};
    const int count = D == 2 ? per_side * per_side : per_side * per_side * per_side;
    for (int c = 0; c < count; ++c) {
        int rest = c;
        ParticleSpec<D> s;
        for (int k = 0; k < D; ++k) {
            idx[k] = rest % per_side, rest /= per_side;
            s.position[k] = (idx[k] + 0.5) * spacing + jitter(rng);
            s.velocity[k] = speed(rng);
        }
        s.radius = radius(rng);
        w.add_particle(s);
    }
    for (int k = 0; k < D; ++k) {
        Vec<D> lo{}, hi{}, n_lo{}, n_hi{};
        hi[k] = side;
        n_lo[k] = 1, n_hi[k] = -1;
        w.add_plane(fmt::format("lo{}", k), lo, n_lo, 0);
        if (polygon_tool && k == D - 1) hi[k] += 8e-3;  // room for the tool
        w.add_plane(fmt::format("hi{}", k), hi, n_hi, 0);
    }
    if (!polygon_tool) {
        w.walls[2 * (D - 1) + 1].velocity[D - 1] = -top_speed;  // the top moves down
        w.walls[1].velocity[0] = -0.5 * top_speed;              // the right side moves in
    } else if constexpr (D == 2) {
        // A triangular tool, apex down, driven down into the packing (and slightly sideways).
        const Index tool = w.add_polyline("tool", {v2(0.5 * side, side + 1e-3), v2(0.5 * side + 5e-3, side + 6e-3),
                                                   v2(0.5 * side - 5e-3, side + 6e-3)},
                                          true, 0);
        w.walls[tool].velocity = v2(0.1 * top_speed, -top_speed);
    }
    w.prepare();
    for (long s = 0; s < steps; ++s) {
        check_step_against_brute_force(w, s, pair_touches, wall_touches);
        if (::testing::Test::HasFatalFailure()) return;
    }
    rebuilds = w.neighbour_rebuilds();
    if (polygon_tool) {
        EXPECT_NEAR(w.walls.back().displacement[D - 1], -top_speed * w.time(), 1e-12);
        EXPECT_GT(-w.walls.back().displacement[D - 1], 0.1 * side);
        return;
    }
    // The walls really moved in (the automatic step shrinks as contacts form: use the elapsed time).
    EXPECT_NEAR(w.walls[2 * (D - 1) + 1].displacement[D - 1], -top_speed * w.time(), 1e-12);
    EXPECT_NEAR(w.walls[1].displacement[0], -0.5 * top_speed * w.time(), 1e-12);
    EXPECT_GT(-w.walls[2 * (D - 1) + 1].displacement[D - 1], 0.05 * side);
}

TEST(CellGrid, WorldContactListEqualsBruteForceWithMovingWalls2D) {
    long rebuilds = 0, pair_touches = 0, wall_touches = 0;
    moving_walls_test<2>(10, 4000, 2e10, 3.0, rebuilds, pair_touches, wall_touches);
    // The test exercised the Verlet list: many rebuilds, many contacts.
    EXPECT_GT(rebuilds, 20);
    EXPECT_GT(pair_touches, 3000);  // measured: 4317 touching pairs and 1394 wall touches over the steps
    EXPECT_GT(wall_touches, 1000);
}

TEST(CellGrid, WorldContactListEqualsBruteForceWithMovingPolygonTool2D) {
    long rebuilds = 0, pair_touches = 0, wall_touches = 0;
    moving_walls_test<2>(10, 6000, 2e10, 4.0, rebuilds, pair_touches, wall_touches, true);
    EXPECT_GT(rebuilds, 50);         // measured: 167
    EXPECT_GT(pair_touches, 1000);   // measured: 1626
    EXPECT_GT(wall_touches, 300);    // measured: 416 (planes and tool)
}

TEST(CellGrid, WorldContactListEqualsBruteForceWithMovingWalls3D) {
    long rebuilds = 0, pair_touches = 0, wall_touches = 0;
    moving_walls_test<3>(5, 1500, 2e6, 0.8, rebuilds, pair_touches, wall_touches);
    EXPECT_GT(rebuilds, 10);
    EXPECT_GT(pair_touches, 1000);  // measured: 1878 and 1435
    EXPECT_GT(wall_touches, 1000);
}

// A 2D polygon tool: a particle near a shared vertex is met once, by the segment that owns the vertex or
// whose face region holds it. When the particle crosses from the vertex region into the face region of the
// segment that did not own the vertex, that segment must already be in the Verlet list, or the contact is
// lost until the next rebuild. A disc (prescribed velocity, overlapping the apex by 10 um) slides slowly
// across the flat apex of a triangle: it must feel k_n (r - d_min) at every step, d_min its distance to the
// triangle.
TEST(CellGrid, PolygonContactSurvivesVertexToFaceCrossing) {
    for (real direction : {-1.0, 1.0}) {
        World<2> w = small_world<2>();
        w.settings.auto_time_step = false;
        w.settings.time_step = 1e-7;
        const real r = 1e-3, y0 = 0.99e-3;
        ParticleSpec<2> s;
        s.position = v2(0, y0);
        s.velocity = v2(direction * 1.0, 0);  // 0.1 um per step
        s.radius = r;
        s.constraint = Constraint::PrescribedVelocity;
        w.add_particle(s);
        // Apex (0, 0); the faces slope 0.06, so the face regions start 59 um either side of the apex line.
        w.add_polyline("tool", {v2(-10e-3, -0.6e-3), v2(10e-3, -0.6e-3), v2(0, 0)}, true, 0);
        w.prepare();
        for (long n = 0; n < 1800; ++n) {  // 0.18 mm of travel, past the region border at 59 um
            const Vec2 x = w.particles.position[0];
            real d_min = 1e9;
            for (const auto& pr : w.primitives)
                d_min = std::min(d_min, norm(closest_point_on_segment<2>(x, pr.vertex[0], pr.vertex[1]).point - x));
            w.step();
            const real expected = 2e10 * (r - d_min);
            ASSERT_GT(expected, 0.0);
            long touching = 0;
            for (std::size_t k = 0; k < w.wall_contacts.size(); ++k) touching += w.wall_contacts.touching(k) ? 1 : 0;
            ASSERT_EQ(touching, 1) << "direction " << direction << ", step " << n << ", x = " << x[0];
            ASSERT_NEAR(norm(w.particles.force[0]), expected, 1e-9 * expected)
                << "direction " << direction << ", step " << n << ", x = " << x[0];
        }
        // A lone particle needs a rebuild only once it has moved a full skin (no other particle can have
        // closed in on it): the first build and one at 0.1 mm.
        EXPECT_GE(w.neighbour_rebuilds(), 2);
    }
}

// ---- Clearances: particles flying fast and alone ----------------------------------------------------

/// CellGrid::clearance against brute force: never above the smallest gap to a particle it must not skip,
/// and equal to it whenever that particle lies within the searched cells' guaranteed reach.
template <int D>
void expect_clearance_is_a_tight_lower_bound(const Cloud<D>& c, real skin, const char* what) {
    CellGrid<D> grid;
    Pairs pairs;
    grid.find_pairs(c.x, c.r, skin, pairs);
    const real r_max = *std::max_element(c.r.begin(), c.r.end());
    const real cell = 2 * r_max + skin;
    const Index n = Index(c.x.size());
    long exact = 0;
    for (int rings : {1, 2, 3}) {
        for (Index p = 0; p < n; ++p) {
            auto skip = [&](Index j) { return (j + p) % 5 == 0; };  // an arbitrary set of partners
            real truth = 1e300;
            for (Index j = 0; j < n; ++j)
                if (j != p && !skip(j)) truth = std::min(truth, norm(c.x[j] - c.x[p]) - c.r[p] - c.r[j]);
            const real bound = grid.clearance(c.x[p], c.r[p], p, rings, skip);
            ASSERT_LE(bound, truth) << what << ", particle " << p << ", rings " << rings;
            if (truth < rings * cell - c.r[p] - r_max) {
                ASSERT_EQ(bound, truth) << what << ", particle " << p << ", rings " << rings;
                ++exact;
            }
        }
    }
    EXPECT_GT(exact, n) << what;  // the exact branch was exercised
}

TEST(CellGrid, ClearanceIsATightLowerBound) {
    for (unsigned seed : {1u, 2u}) {
        expect_clearance_is_a_tight_lower_bound(uniform_cloud<2>(300, 0.1, seed), 1e-4, "sparse 2D");
        expect_clearance_is_a_tight_lower_bound(uniform_cloud<3>(300, 0.04, seed), 1e-4, "sparse 3D");
        expect_clearance_is_a_tight_lower_bound(clustered_cloud<2>(seed), 1e-4, "clustered 2D (hashed)");
        expect_clearance_is_a_tight_lower_bound(clustered_cloud<3>(seed), 1e-4, "clustered 3D (hashed)");
    }
}

/// A resting cluster of discs (spheres) between planes, and three discs fired at 100 m/s: one into the
/// cluster from 40 mm away, one at a plane 35 mm away, one away from everything. Every step the touching
/// pairs must be exactly those of brute force (no contact missed), while the Verlet list is rebuilt far
/// less often than the plain half-skin rule would (that rule: every skin / (2 v dt) = 6 steps) while the
/// fired discs fly alone, the first 3000 steps.
template <int D>
void fast_lone_particles_test(int per_side, long steps, long& rebuilds_in_flight) {
    SmallWorldParams prm;
    prm.friction_coefficient = 0.5;
    prm.normal_stiffness = prm.shear_stiffness = D == 2 ? 2e10 : 2e6;
    World<D> w = small_world<D>(prm);
    w.settings.auto_time_step = false;
    w.settings.time_step = 1e-7;
    const real spacing = 2.7e-3, side = per_side * spacing, r = 1.2e-3;
    const int count = D == 2 ? per_side * per_side : per_side * per_side * per_side;
    for (int c = 0; c < count; ++c) {
        int rest = c;
        Vec<D> x{};
        for (int k = 0; k < D; ++k) x[k] = ((rest % per_side) + 0.5) * spacing, rest /= per_side;
        add_ball<D>(w, x, r);
    }
    Vec<D> centre{};
    for (int k = 0; k < D; ++k) centre[k] = 0.5 * side;
    Vec<D> x_in = centre, v_in{}, x_wall = centre, v_wall{}, x_away = centre, v_away{};
    x_in[0] = -40e-3, v_in[0] = 100.0;                          // into the cluster
    x_wall[D - 1] = -5e-3, v_wall[D - 1] = -100.0;              // at the plane y (z) = -40 mm
    x_away[0] = side + 10e-3, v_away[0] = 100.0;                // away from everything
    const Index into = add_ball<D>(w, x_in, r, v_in);
    const Index at_wall = add_ball<D>(w, x_wall, r, v_wall);
    add_ball<D>(w, x_away, r, v_away);
    Vec<D> plane{}, up{};
    plane[D - 1] = -40e-3, up[D - 1] = 1;
    w.add_plane("floor", plane, up, 0);
    w.prepare();
    long pair_touches = 0, wall_touches = 0;
    for (long s = 0; s < steps; ++s) {
        check_step_against_brute_force(w, s, pair_touches, wall_touches);
        if (::testing::Test::HasFatalFailure()) return;
        if (s == 2999) rebuilds_in_flight = w.neighbour_rebuilds();
    }
    EXPECT_LT(w.particles.velocity[into][0], 50.0) << "the disc fired into the cluster hit it";
    EXPECT_GT(w.particles.velocity[at_wall][D - 1], 0.0) << "the disc fired at the plane bounced";
    EXPECT_GT(pair_touches, 0);
    EXPECT_GT(wall_touches, 0);
}

TEST(CellGrid, FastLoneParticlesNeverMissAContactAndRarelyForceARebuild2D) {
    long rebuilds = 0;
    fast_lone_particles_test<2>(6, 6000, rebuilds);
    EXPECT_LT(rebuilds, 50);  // measured: 13; the half-skin rule alone: 500
}

TEST(CellGrid, FastLoneParticlesNeverMissAContactAndRarelyForceARebuild3D) {
    long rebuilds = 0;
    fast_lone_particles_test<3>(4, 6000, rebuilds);
    EXPECT_LT(rebuilds, 50);  // measured: 24
}

}  // namespace
}  // namespace rockdem::test
