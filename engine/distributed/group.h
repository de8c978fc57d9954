#pragma once

// the processes of one run: a single process, or the ranks `mpirun` started (openmpi). long
// jobs (pushtamp evaluate) shard their work across the group and gather the results on rank 0.
// mpi is initialised only when the process was launched by mpirun, so a plain run never pays for
// it, and a failure on one rank is made every rank's failure instead of a hang.
#include <string>
#include <vector>

namespace pushtamp::distributed {

class Group {
 public:
  // the world of this process: mpi's when launched by mpirun (initialised on first call, finalised
  // at exit), else a group of one
  static const Group& World();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }
  bool launched_by_mpirun() const { return mpi_; }

  // every rank's text on rank 0, in rank order (other ranks get an empty vector). collective:
  // every rank must call it
  std::vector<std::string> GatherToRoot(const std::string& text) const;
  // true on every rank when `ok` is true on every rank (collective)
  bool AllOk(bool ok) const;
  // rank 0's text, on every rank (collective)
  std::string BroadcastFromRoot(const std::string& text) const;

 private:
  Group() = default;
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
};

// whether the environment says mpirun started this process (openmpi, or a pmi launcher)
bool LaunchedByMpirun();

}  // namespace pushtamp::distributed
