#pragma once
// A pressure field on the acoustic mesh as a VTK XML unstructured grid (.vtu, ASCII), for ParaView/meshio/VTK.
// Points in mm (like every geometry output of VTRecon); cells VTK_TETRA (10) or VTK_QUADRATIC_TETRA (24); point
// data pressure_abs_Pa, pressure_real_Pa, pressure_imag_Pa, pressure_dB (20 log10 |p| / 20 uPa), all per unit
// glottal volume velocity (U_in = 1 m^3/s), and a cell data field subdomain = 1. Written atomically.
#include <Eigen/Core>
#include <filesystem>
#include <string>

#include <vtrecon/acoustics/acoustic_mesh.hpp>

namespace vtrecon::acoustics {

void write_pressure_vtu(const AcousticMesh& mesh, const Eigen::VectorXcd& pressure,
                        const std::filesystem::path& file);

}  // namespace vtrecon::acoustics
