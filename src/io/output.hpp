// Output files of a run, in SI units (2D: per metre of thickness, said in each header):
// history.csv (one row per output step), particles.csv (final state), broken_bonds.csv (the crack log).
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "engine/world.hpp"

namespace rockdem {

/// history.csv: time, step, energies, contact and bond counts, and each wall's force and moment.
template <int D>
class HistoryWriter {
public:
    /// `extra_columns`: names (with units) of experiment-specific columns appended to each row.
    HistoryWriter(const std::string& path, const World<D>& world, const std::vector<std::string>& extra_columns = {});
    void write_row(const World<D>& world, const std::vector<real>& extra_values = {});
    void flush() { out_.flush(); }

private:
    std::ofstream out_;
};

template <int D>
void write_particles_csv(const std::string& path, const World<D>& world);
template <int D>
void write_broken_bonds_csv(const std::string& path, const World<D>& world);
/// The specimen as rockdem (and other codes) import it: x,y[,z],radius,material,fixed, at the initial positions.
template <int D>
void write_specimen_csv(const std::string& path, const World<D>& world);

/// "N/m" in 2D (per metre of thickness), "N" in 3D; likewise for energy and moment.
template <int D>
constexpr const char* force_unit() {
    return D == 2 ? "N/m" : "N";
}
template <int D>
constexpr const char* energy_unit() {
    return D == 2 ? "J/m" : "J";
}
template <int D>
constexpr const char* moment_unit() {
    return D == 2 ? "N*m/m" : "N*m";
}

}  // namespace rockdem
