// The campaign across processes (MPI), kept out of the libraries: the CLI's
// `campaign` runs on one World, which is this process alone unless mpirun
// started it (and bearing-cert was built with MPI). Every process validates
// the input itself, runs its share of the sample indices
// (analysis::SampleShare), and rank 0 gathers the outcomes, reduces them with
// analysis::FinishCampaign (which merges by sample index) and alone prints.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace bearing_cert::apps {

/// This process's place in an mpirun job, read from the launcher's
/// environment (OMPI_COMM_WORLD_RANK/SIZE/LOCAL_SIZE, or PMI_RANK/SIZE) with
/// no MPI call: rank 0 of 1 when not started by mpirun.
struct Launch {
  int rank = 0, size = 1, local_size = 1;
  static Launch FromEnvironment();
};

/// Worker threads for this process: the cores it may run on (mpirun binds a
/// process to a core when there are no more processes than cores), shared
/// with the other processes of the job on the machine when it is not bound.
int DefaultThreads(const Launch& launch);

/// False on every process of an mpirun job but rank 0: the CLI prints its
/// error messages there only (every rank fails alike, so one message is shown).
bool ReportsErrors();

/// True when this bearing-cert was built with MPI (BEARING_CERT_MPI).
bool BuiltWithMpi();

class World {
 public:
  /// MPI_Init only when mpirun started this process (and bearing-cert was
  /// built with MPI); otherwise a World of one process, with no MPI call.
  /// @throws InputError when mpirun started several processes of a
  /// bearing-cert built without MPI (each would run the whole campaign).
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Runs `step` on every process (collective). When it throws on any, it
  /// throws on every one: on rank 0 the error of the lowest failing rank
  /// (InputError stays InputError, std::bad_alloc stays bad_alloc, anything
  /// else becomes std::runtime_error), named by its rank when it is not 0;
  /// elsewhere the same type, whose message main() does not print.
  void Agree(const std::function<void()>& step);

  /// Each process's bytes on rank 0, in rank order (empty elsewhere).
  /// Collective; it throws nothing itself (an MPI error aborts the job), so
  /// no process is left waiting.
  std::vector<std::string> Gather(const std::string& local);

  /// Runs `step` on rank 0 only; every process returns its exit status, or
  /// throws as Agree does. The others wait without spinning a core.
  int OnRankZero(const std::function<int()>& step);

 private:
  int rank_ = 0, size_ = 1;
  bool initialized_ = false;
};

}  // namespace bearing_cert::apps
