#include "wave_sources/fnpf/fnpf_record.hpp"

#include <stdexcept>
#include <vector>

#include <H5Cpp.h>

namespace wavebroker::waves::fnpf {

struct FnpfRecord::Impl {
  H5::H5File file;
  H5::DataSet t, eta;
  hsize_t nx = 0, rows = 0;
};

namespace {

void fixed(H5::H5File& f, const char* name, std::span<const double> v) {
  const hsize_t dims[1] = {v.size()};
  H5::DataSet ds = f.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims));
  ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
}

}  // namespace

FnpfRecord::FnpfRecord(const std::string& file, std::span<const double> x,
                       std::span<const double> h)
    : impl_(std::make_unique<Impl>()) {
  try {
    H5::Exception::dontPrint();
    impl_->file = H5::H5File(file, H5F_ACC_TRUNC);
    impl_->nx = x.size();
    fixed(impl_->file, "x", x);
    fixed(impl_->file, "h", h);
    const hsize_t t0[1] = {0}, tmax[1] = {H5S_UNLIMITED}, tchunk[1] = {256};
    H5::DSetCreatPropList tp;
    tp.setChunk(1, tchunk);
    impl_->t = impl_->file.createDataSet("t", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, t0, tmax), tp);
    const hsize_t e0[2] = {0, impl_->nx}, emax[2] = {H5S_UNLIMITED, impl_->nx};
    const hsize_t echunk[2] = {16, impl_->nx};
    H5::DSetCreatPropList ep;
    ep.setChunk(2, echunk);
    impl_->eta = impl_->file.createDataSet("eta", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, e0, emax), ep);
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot create the FNPF record \"" + file + "\": " + e.getDetailMsg());
  }
}

FnpfRecord::~FnpfRecord() {
  try {
    impl_->file.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception&) {
  }
}

void FnpfRecord::append(double t, std::span<const double> eta) {
  Impl& r = *impl_;
  try {
    const hsize_t n = r.rows + 1;
    const hsize_t tsize[1] = {n}, one[1] = {1}, at[1] = {r.rows};
    r.t.extend(tsize);
    H5::DataSpace ts = r.t.getSpace();
    ts.selectHyperslab(H5S_SELECT_SET, one, at);
    r.t.write(&t, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, one), ts);
    const hsize_t esize[2] = {n, r.nx}, count[2] = {1, r.nx}, start[2] = {r.rows, 0};
    r.eta.extend(esize);
    H5::DataSpace es = r.eta.getSpace();
    es.selectHyperslab(H5S_SELECT_SET, count, start);
    r.eta.write(eta.data(), H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, count), es);
    r.rows = n;
    if (r.rows % 50 == 0) r.file.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception& e) {
    throw std::runtime_error("FNPF record: " + e.getDetailMsg());
  }
}

long FnpfRecord::rows() const { return static_cast<long>(impl_->rows); }

}  // namespace wavebroker::waves::fnpf
