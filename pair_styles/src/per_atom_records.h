/* ----------------------------------------------------------------------
   tropdem — a variable-length list of records per owned atom: partner atom ID + N doubles.
   The contact memory (records = contact history) and the contact registry (records = IDs of
   registered partners, N = 0) both keep their data this way, so that it follows the atoms
   through sorting (copy), migration (pack/unpack exchange) and restart files. Buffers use the
   LAMMPS convention: the first double of an atom's chunk is the chunk length.
------------------------------------------------------------------------- */
#ifndef TROPDEM_PER_ATOM_RECORDS_H
#define TROPDEM_PER_ATOM_RECORDS_H

#include "lmptype.h"

#include <vector>

namespace tropdem {

class PerAtomRecords {
 public:
  explicit PerAtomRecords(int nvalue) : nvalue_(nvalue), stride_(1 + nvalue) {}

  int nvalue() const { return nvalue_; }
  int count(int i) const { return (int) data_[i].size() / stride_; }
  LAMMPS_NS::tagint tag(int i, int k) const
  {
    return (LAMMPS_NS::tagint) data_[i][(size_t) k * stride_];
  }
  double *values(int i, int k) { return &data_[i][(size_t) k * stride_ + 1]; }
  const double *values(int i, int k) const { return &data_[i][(size_t) k * stride_ + 1]; }

  // index of the record with partner `t`, or -1
  int find(int i, LAMMPS_NS::tagint t) const
  {
    const std::vector<double> &d = data_[i];
    const double dt = (double) t;
    for (size_t m = 0; m < d.size(); m += stride_)
      if (d[m] == dt) return (int) (m / stride_);
    return -1;
  }
  // append a record (no duplicate check) and return its values
  double *append(int i, LAMMPS_NS::tagint t)
  {
    std::vector<double> &d = data_[i];
    d.push_back((double) t);
    d.resize(d.size() + nvalue_, 0.0);
    return &d[d.size() - nvalue_];
  }
  void remove(int i, int k)
  {
    std::vector<double> &d = data_[i];
    const size_t last = d.size() - stride_;
    if ((size_t) k * stride_ != last)
      for (int m = 0; m < stride_; m++) d[(size_t) k * stride_ + m] = d[last + m];
    d.resize(last);
  }
  void clear(int i) { data_[i].clear(); }
  void clear_all()
  {
    for (auto &d : data_) d.clear();
  }

  void grow(int nmax)
  {
    if ((int) data_.size() < nmax) data_.resize(nmax);
  }
  void copy(int from, int to)
  {
    if (from != to) data_[to] = data_[from];
  }

  // doubles one atom occupies in an exchange or restart buffer
  int packed_size(int i) const { return 1 + (int) data_[i].size(); }
  int max_packed_size(int n) const
  {
    int m = 1;
    for (int i = 0; i < n; i++)
      if (packed_size(i) > m) m = packed_size(i);
    return m;
  }
  int pack(int i, double *buf) const
  {
    const std::vector<double> &d = data_[i];
    buf[0] = (double) (1 + d.size());
    for (size_t m = 0; m < d.size(); m++) buf[1 + m] = d[m];
    return 1 + (int) d.size();
  }
  int unpack(int i, const double *buf)
  {
    const int n = (int) buf[0];
    data_[i].assign(buf + 1, buf + n);
    return n;
  }

  double memory_usage() const
  {
    double bytes = (double) data_.size() * sizeof(std::vector<double>);
    for (const auto &d : data_) bytes += (double) d.capacity() * sizeof(double);
    return bytes;
  }

 private:
  int nvalue_, stride_;
  std::vector<std::vector<double>> data_;
};

}    // namespace tropdem

#endif
