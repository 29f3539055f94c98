// ParaView output: the .vtu files of a frame and the .pvd collection. These tests check the files' XML
// structure; tests/io/vtk_readback.py reads the sample series written by VtkWriter.SampleForReadback back with
// VTK's own reader (CTest vtk_readback).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/vtk_writer.hpp"
#include "support/world_builder.hpp"

using namespace rockdem;
using namespace rockdem::test;
namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// NumberOfPoints and NumberOfCells of a .vtu's Piece.
std::pair<long, long> piece_counts(const fs::path& p) {
    const std::string s = read_text(p);
    std::smatch m;
    if (!std::regex_search(s, m, std::regex("NumberOfPoints=\"(\\d+)\" NumberOfCells=\"(\\d+)\""))) return {-1, -1};
    return {std::stol(m[1]), std::stol(m[2])};
}

long count(const std::string& s, const std::string& what) {
    long c = 0;
    for (std::size_t k = s.find(what); k != std::string::npos; k = s.find(what, k + 1)) ++c;
    return c;
}

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("rockdem_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    return d;
}

/// Mark bond (a, b) broken at time t, as World::step would.
template <int D>
void break_bond(World<D>& w, Index a, Index b, real t) {
    for (std::size_t k = 0; k < w.contacts.size(); ++k)
        if (w.contacts.i[k] == a && w.contacts.j[k] == b) w.contacts.state[k] &= std::uint8_t(~kBonded);
    BondBreak<D> e;
    e.time = t;
    e.i = a, e.j = b;
    e.mode = BreakMode::Tensile;
    w.broken_bonds.push_back(e);
}

/// 2D sample: a row of four bonded discs (bond 1-2 broken) and a loose one; a floor plane and a closed
/// four-sided tool. Fragments: {0, 1} = 0, {2, 3} = 1, {4} = 2.
World<2> sample_2d() {
    SmallWorldParams prm;
    prm.bond_tensile_strength = 1e12;
    prm.bond_shear_strength = 1e12;
    World<2> w = small_world<2>(prm);
    for (int k = 0; k < 4; ++k) add_ball(w, v2(0.02 * k, 0.0), 0.01);
    add_ball(w, v2(0.1, 0.0), 0.007);
    w.add_bond(0, 1);
    w.add_bond(1, 2);
    w.add_bond(2, 3);
    break_bond(w, 1, 2, 0.0);
    w.particles.velocity[3] = v2(1.0, 2.0);
    w.particles.angular_velocity[3] = 5.0;
    w.particles.position[3] = w.particles.position[3] + v2(0.001, 0.0);
    w.contacts.normal_force[0] = 123.0;  // bond 0-1
    w.contacts.load[0].force = v2(3.0, 4.0);
    w.add_plane("floor", v2(0.0, -0.05), v2(0.0, 1.0), 0);
    w.add_polyline("tool", {v2(-0.06, 0.0), v2(-0.04, 0.0), v2(-0.04, 0.03), v2(-0.06, 0.03)}, true, 0);
    return w;
}

/// 3D sample: three bonded spheres in a row (bond 1-2 broken); a floor plane, a two-triangle tool and a bar.
World<3> sample_3d() {
    SmallWorldParams prm;
    prm.bond_tensile_strength = 1e12;
    prm.bond_shear_strength = 1e12;
    World<3> w = small_world<3>(prm);
    for (int k = 0; k < 3; ++k) add_ball(w, v3(0.02 * k, 0.0, 0.0), 0.01);
    w.add_bond(0, 1);
    w.add_bond(1, 2);
    break_bond(w, 1, 2, 0.0);
    w.add_plane("floor", v3(0, 0, -0.05), v3(0, 0, 1), 0);
    Wall<3> tool;
    tool.name = "tool";
    std::vector<WallPrimitive<3>> tris(2);
    for (auto& t : tris) t.kind = PrimitiveKind::Triangle;
    tris[0].vertex = {v3(-0.05, -0.02, 0), v3(-0.03, -0.02, 0), v3(-0.03, 0.02, 0)};
    tris[1].vertex = {v3(-0.05, -0.02, 0), v3(-0.03, 0.02, 0), v3(-0.05, 0.02, 0)};
    w.add_wall(tool, tris);
    Wall<3> bar;
    bar.name = "bar";
    WallPrimitive<3> s;
    s.kind = PrimitiveKind::Segment;
    s.vertex = {v3(0, 0, 0.05), v3(0.04, 0, 0.05), Vec3{}};
    w.add_wall(bar, {s});
    return w;
}

}  // namespace

TEST(VtkWriter, Base64MatchesTheStandardVectors) {
    auto b64 = [](const std::string& s) { return base64_encode(s.data(), s.size()); };
    EXPECT_EQ(b64(""), "");
    EXPECT_EQ(b64("M"), "TQ==");
    EXPECT_EQ(b64("Ma"), "TWE=");
    EXPECT_EQ(b64("Man"), "TWFu");
    EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
    const unsigned char bytes[] = {0xff, 0xfe, 0x00, 0x10};
    EXPECT_EQ(base64_encode(bytes, 4), "//4AEA==");
}

TEST(VtkWriter, TwoDimensionalFrameHasParticlesBondsAndWalls) {
    const fs::path dir = fresh_dir("vtk2d");
    World<2> w = sample_2d();
    {
        VtkSeries<2> series(dir.string(), "run");
        series.write_frame(w);
        EXPECT_EQ(series.frame_count(), 1);
        EXPECT_EQ(series.frame_file(0, "bonds"), "run_bonds_000000.vtu");
    }
    ASSERT_TRUE(fs::exists(dir / "run.pvd"));
    for (const char* part : {"particles", "bonds", "walls"})
        ASSERT_TRUE(fs::exists(dir / fmt::format("run_{}_000000.vtu", part))) << part;
    // 5 particles, one vertex each; 3 bond lines (2 intact, 1 broken) over the 5 centres; walls: the
    // plane's line and the tool's 4 segments, 2 points each.
    EXPECT_EQ(piece_counts(dir / "run_particles_000000.vtu"), std::make_pair(5L, 5L));
    EXPECT_EQ(piece_counts(dir / "run_bonds_000000.vtu"), std::make_pair(5L, 3L));
    EXPECT_EQ(piece_counts(dir / "run_walls_000000.vtu"), std::make_pair(10L, 5L));
    const std::string particles = read_text(dir / "run_particles_000000.vtu");
    for (const char* name : {"radius", "velocity", "displacement", "angular_velocity", "intact_bonds", "fragment"})
        EXPECT_NE(particles.find(fmt::format("Name=\"{}\"", name)), std::string::npos) << name;
    EXPECT_NE(particles.find("header_type=\"UInt64\""), std::string::npos);
    EXPECT_NE(particles.find("format=\"binary\""), std::string::npos);
    EXPECT_NE(read_text(dir / "run_bonds_000000.vtu").find("type=\"UInt8\" Name=\"intact\""), std::string::npos);
    fs::remove_all(dir);
}

TEST(VtkWriter, ThreeDimensionalWallsAreQuadsTrianglesAndLines) {
    const fs::path dir = fresh_dir("vtk3d");
    World<3> w = sample_3d();
    VtkSeries<3> series(dir.string(), "cut");
    series.write_frame(w);
    EXPECT_EQ(piece_counts(dir / "cut_particles_000000.vtu"), std::make_pair(3L, 3L));
    EXPECT_EQ(piece_counts(dir / "cut_bonds_000000.vtu"), std::make_pair(3L, 2L));
    // The plane's quad (4 points), two triangles (3 each), the bar (2).
    EXPECT_EQ(piece_counts(dir / "cut_walls_000000.vtu"), std::make_pair(12L, 4L));
    fs::remove_all(dir);
}

TEST(VtkWriter, CollectionIsValidAfterEveryFrame) {
    const fs::path dir = fresh_dir("vtkpvd");
    World<2> w = sample_2d();
    VtkSeries<2> series(dir.string(), "run");
    series.write_frame(w);
    EXPECT_EQ(count(read_text(dir / "run.pvd"), "<DataSet "), 3);
    series.write_frame(w);
    const std::string pvd = read_text(dir / "run.pvd");  // before finish(): already complete
    EXPECT_EQ(count(pvd, "<DataSet "), 6);
    EXPECT_NE(pvd.find("file=\"run_walls_000001.vtu\""), std::string::npos);
    EXPECT_NE(pvd.find("</VTKFile>"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "run.pvd.tmp"));
    fs::remove_all(dir);
}

TEST(VtkWriter, BrokenBondThatLeftTheContactListIsStillWritten) {
    const fs::path dir = fresh_dir("vtkgone");
    World<2> w = sample_2d();
    // Drop the broken pair 1-2 from the contact list, as a rebuild does once the particles are apart.
    ContactList<2> kept;
    for (std::size_t k = 0; k < w.contacts.size(); ++k)
        if (!(w.contacts.i[k] == 1 && w.contacts.j[k] == 2)) kept.push_back_copy(w.contacts, k);
    w.contacts = kept;
    write_bonds_vtu((dir.string() + ".vtu"), w);
    EXPECT_EQ(piece_counts(dir.string() + ".vtu"), std::make_pair(5L, 3L));
    fs::remove(dir.string() + ".vtu");
}

// Writes the sample series that tests/io/vtk_readback.py checks with VTK's reader (CTest vtk_readback sets
// ROCKDEM_VTK_OUT): frame 0 of the 2D sample as built, frame 1 after two time steps; one 3D frame.
TEST(VtkWriter, SampleForReadback) {
    const char* env = std::getenv("ROCKDEM_VTK_OUT");
    const fs::path dir = env ? fs::path(env) : fresh_dir("vtksample");
    fs::remove_all(dir);
    {
        World<2> w = sample_2d();
        VtkSeries<2> series(dir.string(), "sample2d");
        series.write_frame(w);
        w.prepare();
        w.run(2);
        series.write_frame(w);
    }
    {
        World<3> w = sample_3d();
        VtkSeries<3> series(dir.string(), "sample3d");
        series.write_frame(w);
    }
    EXPECT_TRUE(fs::exists(dir / "sample2d.pvd"));
    EXPECT_TRUE(fs::exists(dir / "sample2d_particles_000001.vtu"));
    EXPECT_TRUE(fs::exists(dir / "sample3d_walls_000000.vtu"));
    if (!env) fs::remove_all(dir);
}
