#include <vtrecon/acoustics/write_pressure_vtu.hpp>

#include <algorithm>
#include <cmath>
#include <ostream>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::acoustics {
namespace {

template <typename F>
void data_array(std::ostream& o, const char* name, int n, F value) {
  o << "        <DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) o << value(i) << (i % 6 == 5 ? '\n' : ' ');
  o << "\n        </DataArray>\n";
}

}  // namespace

void write_pressure_vtu(const AcousticMesh& mesh, const Eigen::VectorXcd& p, const std::filesystem::path& file) {
  if (p.size() != mesh.num_nodes())
    throw RunError("write_pressure_vtu: " + std::to_string(p.size()) + " values for " +
                   std::to_string(mesh.num_nodes()) + " nodes");
  const int n = mesh.num_nodes(), m = mesh.num_elements(), per = static_cast<int>(mesh.elements.cols());
  write_file_atomic(file, [&](std::ostream& o) {
    o.precision(9);
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << m << "\">\n"
      << "      <PointData Scalars=\"pressure_abs_Pa\">\n";
    data_array(o, "pressure_abs_Pa", n, [&](int i) { return std::abs(p[i]); });
    data_array(o, "pressure_real_Pa", n, [&](int i) { return p[i].real(); });
    data_array(o, "pressure_imag_Pa", n, [&](int i) { return p[i].imag(); });
    data_array(o, "pressure_dB", n, [&](int i) { return 20 * std::log10(std::max(std::abs(p[i]), 1e-30) / 2e-5); });
    o << "      </PointData>\n      <CellData Scalars=\"subdomain\">\n"
      << "        <DataArray type=\"Int32\" Name=\"subdomain\" format=\"ascii\">\n";
    for (int t = 0; t < m; ++t) o << 1 << (t % 20 == 19 ? '\n' : ' ');
    o << "\n        </DataArray>\n      </CellData>\n      <Points>\n"
      << "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (int i = 0; i < n; ++i)
      o << mesh.nodes(i, 0) * 1e3 << ' ' << mesh.nodes(i, 1) * 1e3 << ' ' << mesh.nodes(i, 2) * 1e3 << '\n';
    o << "        </DataArray>\n      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (int t = 0; t < m; ++t) {
      for (int k = 0; k < per; ++k) o << mesh.elements(t, k) << ' ';
      o << '\n';
    }
    o << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (int t = 0; t < m; ++t) o << static_cast<long>(t + 1) * per << (t % 20 == 19 ? '\n' : ' ');
    o << "\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (int t = 0; t < m; ++t) o << (per == 4 ? 10 : 24) << (t % 20 == 19 ? '\n' : ' ');
    o << "\n        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  });
}

}  // namespace vtrecon::acoustics
