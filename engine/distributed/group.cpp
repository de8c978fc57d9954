#include "engine/distributed/group.h"

// the c api only (openmpi would bring its deprecated c++ bindings along)
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdlib>

#include "engine/common/error.h"

namespace pushtamp::distributed {

namespace {

void Check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw Error(std::string("mpi: ") + what + " failed (code " + std::to_string(code) + ")");
}

void FinalizeAtExit() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

}  // namespace

bool LaunchedByMpirun() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(var)) return true;
  }
  return false;
}

const Group& Group::World() {
  static const Group world = [] {
    Group g;
    if (!LaunchedByMpirun()) return g;
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      // errors come back as codes (turned into pushtamp::Error), not as an abort of every rank
      Check(MPI_Init(nullptr, nullptr), "MPI_Init");
      std::atexit(FinalizeAtExit);
    }
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    Check(MPI_Comm_rank(MPI_COMM_WORLD, &g.rank_), "MPI_Comm_rank");
    Check(MPI_Comm_size(MPI_COMM_WORLD, &g.size_), "MPI_Comm_size");
    g.mpi_ = true;
    return g;
  }();
  return world;
}

std::vector<std::string> Group::GatherToRoot(const std::string& text) const {
  if (!mpi_) return {text};
  const int length = static_cast<int>(text.size());
  std::vector<int> lengths(is_root() ? static_cast<size_t>(size_) : 0);
  Check(MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::vector<int> offsets(lengths.size());
  int total = 0;
  for (size_t i = 0; i < lengths.size(); ++i) {
    offsets[i] = total;
    total += lengths[i];
  }
  std::string all(static_cast<size_t>(total), '\0');
  Check(MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  std::vector<std::string> out;
  for (size_t i = 0; i < lengths.size(); ++i) out.push_back(all.substr(offsets[i], lengths[i]));
  return out;
}

bool Group::AllOk(bool ok) const {
  if (!mpi_) return ok;
  int mine = ok ? 1 : 0, all = 0;
  Check(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
  return all == 1;
}

std::string Group::BroadcastFromRoot(const std::string& text) const {
  if (!mpi_) return text;
  int length = static_cast<int>(text.size());
  Check(MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string out = is_root() ? text : std::string(static_cast<size_t>(length), '\0');
  Check(MPI_Bcast(out.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return out;
}

}  // namespace pushtamp::distributed
