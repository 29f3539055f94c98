#include "io/output.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/os.h>

#include "core/error.hpp"

namespace rockdem {

namespace {
const char* kAxis[3] = {"x", "y", "z"};

std::string system_reason() { return errno ? std::string(": ") + std::strerror(errno) : std::string(); }
}  // namespace

void prepare_output_folder(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw InputError(dir, "--out", "cannot create the output folder: " + ec.message());
    if (!fs::is_directory(dir, ec)) throw InputError(dir, "--out", "is not a folder");
    const std::string probe = (fs::path(dir) / ".rockdem_write_test").string();
    errno = 0;
    std::ofstream out(probe);
    out << "rockdem\n";
    out.close();
    if (!out) throw InputError(dir, "--out", "cannot write into the output folder" + system_reason());
    fs::remove(probe, ec);
}

std::ofstream open_output(const std::string& path) {
    errno = 0;
    std::ofstream out(path);
    if (!out) throw RunError("cannot write " + path + system_reason());
    return out;
}

void close_output(std::ofstream& out, const std::string& path) {
    errno = 0;
    out.close();
    if (!out) throw RunError("cannot write " + path + system_reason());
}

void write_output(const std::string& path, const std::string& text) {
    std::ofstream out = open_output(path);
    out << text;
    close_output(out, path);
}

template <int D>
HistoryWriter<D>::HistoryWriter(const std::string& path, const World<D>& world, const std::vector<std::string>& extra_columns)
    : path_(path), out_(open_output(path)) {
    out_ << "time [s],step,kinetic_energy [" << energy_unit<D>() << "],elastic_energy [" << energy_unit<D>()
         << "],contacts,intact_bonds,broken_bonds";
    for (const auto& w : world.walls) {
        for (int k = 0; k < D; ++k) out_ << ',' << w.name << "_force_" << kAxis[k] << " [" << force_unit<D>() << ']';
        if constexpr (D == 2)
            out_ << ',' << w.name << "_moment [" << moment_unit<D>() << ']';
        else
            for (int k = 0; k < 3; ++k) out_ << ',' << w.name << "_moment_" << kAxis[k] << " [" << moment_unit<D>() << ']';
        for (int k = 0; k < D; ++k) out_ << ',' << w.name << "_displacement_" << kAxis[k] << " [m]";
        out_ << ',' << w.name << "_work [" << energy_unit<D>() << ']';
    }
    for (const auto& c : extra_columns) out_ << ',' << c;
    out_ << '\n';
}

template <int D>
void HistoryWriter<D>::flush() {
    errno = 0;
    out_.flush();
    if (!out_) throw RunError("cannot write " + path_ + system_reason());
}

template <int D>
void HistoryWriter<D>::write_row(const World<D>& world, const std::vector<real>& extra_values) {
    std::string row = fmt::format("{:.9g},{},{:.9g},{:.9g},{},{},{}", world.time(), world.step_count(), world.kinetic_energy(),
                                  world.elastic_energy(), world.touching_contact_count(), world.intact_bond_count(),
                                  world.broken_bond_count());
    for (const auto& w : world.walls) {
        for (int k = 0; k < D; ++k) row += fmt::format(",{:.9g}", w.force[k]);
        if constexpr (D == 2)
            row += fmt::format(",{:.9g}", w.moment);
        else
            for (int k = 0; k < 3; ++k) row += fmt::format(",{:.9g}", w.moment[k]);
        for (int k = 0; k < D; ++k) row += fmt::format(",{:.9g}", w.displacement[k]);
        row += fmt::format(",{:.9g}", w.work);
    }
    for (real v : extra_values) row += fmt::format(",{:.9g}", v);
    out_ << row << '\n';
}

template <int D>
void write_particles_csv(const std::string& path, const World<D>& world) {
    std::ofstream out = open_output(path);
    out << "id";
    for (int k = 0; k < D; ++k) out << ',' << kAxis[k] << " [m]";
    for (int k = 0; k < D; ++k) out << ",v" << kAxis[k] << " [m/s]";
    if constexpr (D == 2)
        out << ",wz [rad/s]";
    else
        out << ",wx [rad/s],wy [rad/s],wz [rad/s]";
    out << ",radius [m],intact_bonds\n";
    const auto bonds = world.intact_bonds_per_particle();
    const auto& p = world.particles;
    for (Index i : world.index_of_id()) {  // by input number, whatever the World's present numbering
        std::string row = fmt::format("{}", p.id[std::size_t(i)]);
        for (int k = 0; k < D; ++k) row += fmt::format(",{:.12g}", p.position[i][k]);
        for (int k = 0; k < D; ++k) row += fmt::format(",{:.9g}", p.velocity[i][k]);
        if constexpr (D == 2)
            row += fmt::format(",{:.9g}", p.angular_velocity[i]);
        else
            for (int k = 0; k < 3; ++k) row += fmt::format(",{:.9g}", p.angular_velocity[i][k]);
        row += fmt::format(",{:.9g},{}\n", p.radius[i], bonds[i]);
        out << row;
    }
    close_output(out, path);
}

template <int D>
void write_broken_bonds_csv(const std::string& path, const World<D>& world) {
    std::ofstream out = open_output(path);
    out << "time [s],step,particle_i,particle_j";
    for (int k = 0; k < D; ++k) out << ',' << kAxis[k] << " [m]";
    out << ",mode,normal_force [" << force_unit<D>() << "],shear_force [" << force_unit<D>() << "]\n";
    const auto& id = world.particles.id;
    for (const auto& e : world.broken_bonds) {
        const Index a = id[std::size_t(e.i)], b = id[std::size_t(e.j)];  // input numbers
        std::string row = fmt::format("{:.9g},{},{},{}", e.time, e.step, std::min(a, b), std::max(a, b));
        for (int k = 0; k < D; ++k) row += fmt::format(",{:.9g}", e.point[k]);
        row += fmt::format(",{},{:.9g},{:.9g}\n", break_mode_name(e.mode), e.normal_force, e.shear_force);
        out << row;
    }
    close_output(out, path);
}

template <int D>
void write_specimen_csv(const std::string& path, const World<D>& world) {
    std::ofstream out = open_output(path);
    out << (D == 2 ? "x,y" : "x,y,z") << ",radius,material,fixed\n";
    const auto& p = world.particles;
    for (Index i : world.index_of_id()) {  // in the input's order
        std::string row;
        for (int k = 0; k < D; ++k) row += fmt::format("{:.17g},", p.initial_position[i][k]);
        row += fmt::format("{:.17g},{},{}\n", p.radius[i], world.materials[std::size_t(p.material[i])].name,
                           p.constraint[i] == Constraint::Fixed ? 1 : p.constraint[i] == Constraint::Pinned ? 2 : 0);
        out << row;
    }
    close_output(out, path);
}

template class HistoryWriter<2>;
template class HistoryWriter<3>;
template void write_particles_csv<2>(const std::string&, const World<2>&);
template void write_particles_csv<3>(const std::string&, const World<3>&);
template void write_broken_bonds_csv<2>(const std::string&, const World<2>&);
template void write_broken_bonds_csv<3>(const std::string&, const World<3>&);
template void write_specimen_csv<2>(const std::string&, const World<2>&);
template void write_specimen_csv<3>(const std::string&, const World<3>&);

}  // namespace rockdem
