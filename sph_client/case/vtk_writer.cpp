#include "sph_client/case/vtk_writer.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wavebroker::sph {

namespace {

// One appended data array: its XML declaration and its bytes (with the UInt64 size header).
struct Block {
  std::string name, type;
  int components;
  std::string bytes;
};

template <class T>
Block block(std::string name, std::string type, int components, const std::vector<T>& values) {
  Block b{std::move(name), std::move(type), components, {}};
  const std::uint64_t n = values.size() * sizeof(T);
  b.bytes.append(reinterpret_cast<const char*>(&n), sizeof n);
  b.bytes.append(reinterpret_cast<const char*>(values.data()), n);
  return b;
}

template <int D>
std::array<double, 3> xyz(const Vec<D>& v) {
  if constexpr (D == 2) {
    return {v[0], 0.0, v[1]};
  } else {
    return {v[0], v[1], v[2]};
  }
}

}  // namespace

VtkSeriesWriter::VtkSeriesWriter(std::string dir, std::string stem)
    : dir_(std::move(dir)), stem_(std::move(stem)) {}

template <int D>
std::string VtkSeriesWriter::write(const Particles<D>& P, const TaitEos& eos, double t) {
  static_assert(sizeof(double) == 8);
  const std::size_t n = P.size();
  std::vector<double> points, velocity, pressure(n), density(n), mass(n);
  std::vector<std::uint8_t> kind(n), cell_types(n, 1);  // VTK_VERTEX
  std::vector<std::int64_t> connectivity(n), offsets(n);
  points.reserve(3 * n);
  velocity.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (double c : xyz<D>(P.pos[i])) points.push_back(c);
    for (double c : xyz<D>(P.vel[i])) velocity.push_back(c);
    pressure[i] = eos.pressure(P.rho[i]);
    density[i] = P.rho[i];
    mass[i] = P.mass[i];
    kind[i] = static_cast<std::uint8_t>(P.kind[i]);
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  const std::vector<Block> point_data = {
      block("velocity", "Float64", 3, velocity), block("pressure", "Float64", 1, pressure),
      block("density", "Float64", 1, density), block("kind", "UInt8", 1, kind),
      block("mass", "Float64", 1, mass)};
  const Block pts = block("Points", "Float64", 3, points);
  const std::vector<Block> cells = {block("connectivity", "Int64", 1, connectivity),
                                    block("offsets", "Int64", 1, offsets),
                                    block("types", "UInt8", 1, cell_types)};

  std::ostringstream xml;
  xml.precision(12);
  std::uint64_t offset = 0;
  const auto decl = [&](const Block& b) {
    xml << "        <DataArray type=\"" << b.type << "\" Name=\"" << b.name
        << "\" NumberOfComponents=\"" << b.components << "\" format=\"appended\" offset=\""
        << offset << "\"/>\n";
    offset += b.bytes.size();
  };
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <FieldData>\n"
      << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
         "format=\"ascii\">"
      << t << "</DataArray>\n"
      << "    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
      << "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  for (const auto& b : point_data) decl(b);
  xml << "      </PointData>\n      <Points>\n";
  decl(pts);
  xml << "      </Points>\n      <Cells>\n";
  for (const auto& b : cells) decl(b);
  xml << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
      << "  <AppendedData encoding=\"raw\">\n   _";

  char name[64];
  std::snprintf(name, sizeof name, "_%05zu.vtu", entries_.size());
  const std::string file = stem_ + name;
  const std::string path = dir_ + "/" + file;
  std::ofstream out(path, std::ios::binary);
  out << xml.str();
  for (const auto& b : point_data) out << b.bytes;
  out << pts.bytes;
  for (const auto& b : cells) out << b.bytes;
  out << "\n  </AppendedData>\n</VTKFile>\n";
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the VTK snapshot");
  entries_.emplace_back(t, file);
  write_collection();
  return path;
}

void VtkSeriesWriter::write_collection() const {
  const std::string path = collection_path();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "  <Collection>\n";
    out.precision(10);
    for (const auto& [t, file] : entries_) {
      out << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
    }
    out << "  </Collection>\n</VTKFile>\n";
    if (!out) throw std::runtime_error(tmp + ": cannot write the VTK collection");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot replace the VTK collection");
  }
}

template std::string VtkSeriesWriter::write<2>(const Particles<2>&, const TaitEos&, double);
template std::string VtkSeriesWriter::write<3>(const Particles<3>&, const TaitEos&, double);

}  // namespace wavebroker::sph
