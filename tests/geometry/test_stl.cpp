// STL reading (ASCII and binary) with malformed files, and the built-in pick mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/error.hpp"
#include "geometry/stl.hpp"

using namespace rockdem;

namespace {
std::string temp_file(const std::string& name, const std::string& content) {
    const auto path = std::filesystem::temp_directory_path() / ("rockdem_test_" + name);
    std::ofstream(path, std::ios::binary) << content;
    return path.string();
}
const char* kTetra = R"(solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
endsolid tetra
)";
}  // namespace

TEST(Stl, ReadsAsciiWithScale) {
    const TriangleMesh m = read_stl(temp_file("a.stl", kTetra), 1e-3);  // mm -> m
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_DOUBLE_EQ(m.triangles[0][1][1], 1e-3);
    EXPECT_DOUBLE_EQ(m.upper()[2], 1e-3);
}

TEST(Stl, BinaryRoundTrip) {
    const TriangleMesh a = read_stl(temp_file("b.stl", kTetra));
    const std::string path = (std::filesystem::temp_directory_path() / "rockdem_test_bin.stl").string();
    write_stl(path, a);
    EXPECT_EQ(std::filesystem::file_size(path), 84u + 50u * 2u);
    const TriangleMesh b = read_stl(path);
    ASSERT_EQ(b.triangles.size(), 2u);
    for (int v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(float(b.triangles[1][std::size_t(v)][k]), float(a.triangles[1][std::size_t(v)][k]));
}

TEST(Stl, MalformedFilesAreClearErrors) {
    auto message = [](const std::string& content) {
        try {
            read_stl(temp_file("bad.stl", content));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    std::string truncated = kTetra;
    truncated.resize(truncated.find("endloop"));
    EXPECT_NE(message(truncated).find("truncated"), std::string::npos) << message(truncated);
    std::string bad_number = kTetra;
    bad_number.replace(bad_number.find("0 1 0"), 5, "0 x 0");
    EXPECT_NE(message(bad_number).find("not a number"), std::string::npos);
    std::string degenerate = kTetra;
    degenerate.replace(degenerate.find("0 1 0"), 5, "0 0 0");
    EXPECT_NE(message(degenerate).find("degenerate"), std::string::npos);
    EXPECT_NE(message("solid empty\nendsolid empty\n").find("no triangles"), std::string::npos);
    EXPECT_NE(message(std::string(120, '\x01')).find("neither ASCII"), std::string::npos);
    EXPECT_THROW(read_stl("/nonexistent/tool.stl"), InputError);
}

TEST(Stl, ConicalPickHasItsTipAndCone) {
    const real half = 40.0 * std::numbers::pi / 180.0, length = 0.05;
    const TriangleMesh sharp = conical_pick(half, 0.0, length);
    EXPECT_NEAR(sharp.lower()[2], 0.0, 1e-15);
    EXPECT_NEAR(sharp.upper()[0], length * std::tan(half), 1e-12);
    const TriangleMesh rounded = conical_pick(half, 0.002, length);
    // The rounded tip's lowest point is the sphere's pole: centre r/sin(half) above the sharp apex, minus r.
    EXPECT_NEAR(rounded.lower()[2], 0.002 / std::sin(half) - 0.002, 1e-12);
    EXPECT_GT(rounded.triangles.size(), sharp.triangles.size());
}
