#pragma once
// The FNPF model's time series in HDF5 (spec key "record": {"file": "...", "every": n}: the
// initial state and every n-th step):
//   /x [m] (nx)       column positions          /h [m] (nx)  still-water depth
//   /t [s] (steps)    recorded times            /eta [m] (steps x nx)  the free surface
// Extendible, chunked datasets, flushed every 50 rows and on destruction, so a run that stops
// early (or a broker that is killed) leaves the rows written before it.

#include <memory>
#include <span>
#include <string>

namespace wavebroker::waves::fnpf {

class FnpfRecord {
 public:
  /// Creates (truncates) `file`; throws std::runtime_error naming it when that fails.
  FnpfRecord(const std::string& file, std::span<const double> x, std::span<const double> h);
  ~FnpfRecord();
  FnpfRecord(const FnpfRecord&) = delete;
  FnpfRecord& operator=(const FnpfRecord&) = delete;

  void append(double t, std::span<const double> eta);
  long rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wavebroker::waves::fnpf
