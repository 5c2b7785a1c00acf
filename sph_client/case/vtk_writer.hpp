#pragma once
// Particle snapshots for ParaView: one VTK XML UnstructuredGrid file (.vtu) per snapshot, the
// particles as vertex cells, data in raw appended binary (little-endian, UInt64 block headers),
// and a collection file (.pvd) that lists every snapshot with its simulated time, rewritten
// after each snapshot so it is valid whenever the run stops.
//
// Point data: velocity [m/s] (3 components), pressure [Pa] (from the current density, eq. 8),
// density [kg/m^3], kind (0 fluid, 1 wall, ... as ParticleKind), mass [kg]. 2-D positions (x, z)
// are written as (x, 0, z), so ParaView shows the x-z plane with z up.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/tait_eos.hpp"

namespace wavebroker::sph {

class VtkSeriesWriter {
 public:
  /// Snapshots go to dir/<stem>_NNNNN.vtu, the collection to dir/<stem>.pvd (dir must exist).
  VtkSeriesWriter(std::string dir, std::string stem);

  /// Writes one snapshot at simulated time t [s]; returns its path. Throws std::runtime_error
  /// naming the file when it cannot be written.
  template <int D>
  std::string write(const Particles<D>& P, const TaitEos& eos, double t);

  std::size_t snapshots() const { return entries_.size(); }
  std::string collection_path() const { return dir_ + "/" + stem_ + ".pvd"; }

 private:
  void write_collection() const;

  std::string dir_, stem_;
  std::vector<std::pair<double, std::string>> entries_;  // (t, file name)
};

extern template std::string VtkSeriesWriter::write<2>(const Particles<2>&, const TaitEos&, double);
extern template std::string VtkSeriesWriter::write<3>(const Particles<3>&, const TaitEos&, double);

}  // namespace wavebroker::sph
