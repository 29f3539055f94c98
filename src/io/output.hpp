// Output files of a run, in SI units (2D: per metre of thickness, said in each header):
// history.csv (one row per output step), particles.csv (final state), broken_bonds.csv (the crack log).
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "engine/world.hpp"

namespace rockdem {

/// Creates the output folder `dir` (and its parents) and writes a test file into it, before any work is
/// done; InputError naming the folder when it cannot be used (a file of that name, no permission, a name
/// too long).
void prepare_output_folder(const std::string& dir);
/// An output file opened for writing (replacing it); RunError naming the file and the system's reason.
std::ofstream open_output(const std::string& path);
/// Flushes and closes `out`; RunError naming the file when anything written to it was lost (disk full).
void close_output(std::ofstream& out, const std::string& path);
/// `text` into the file `path`, checked as open_output and close_output do.
void write_output(const std::string& path, const std::string& text);

/// history.csv: time, step, energies, contact and bond counts, and each wall's force and moment.
template <int D>
class HistoryWriter {
public:
    /// `extra_columns`: names (with units) of experiment-specific columns appended to each row.
    HistoryWriter(const std::string& path, const World<D>& world, const std::vector<std::string>& extra_columns = {});
    void write_row(const World<D>& world, const std::vector<real>& extra_values = {});
    /// Writes what is buffered; RunError when a row could not be written.
    void flush();

private:
    std::string path_;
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
