#pragma once
// Spreading sweep cases over MPI ranks (built with REPMON_WITH_MPI). Rank 0 coordinates: it owns
// the output folder and the journal, hands out one case at a time to whichever rank asks
// (dynamic load balancing: a rank asks again as soon as its case is done), and runs cases on its
// own threads meanwhile. Only rank 0's main thread calls MPI (MPI_THREAD_FUNNELED). Every rank
// writes its case folders itself, so --out must be on a file system all ranks share.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace repmon::experiments::mpi {

/// Whether this build has MPI and the process was started by an MPI launcher (mpirun, srun).
/// Without a launcher a build with MPI runs as a single process, as a build without it does.
bool Launched();

/// MPI_Init_thread on construction and MPI_Finalize on destruction, when Launched().
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

/// Rank 0 tells the others whether set-up went well (they wait here); returns `ok` on every rank.
bool BroadcastReady(const Session& session, bool ok);

/// Rank 0: runs `pending` cases, `run_local(k)` on `local_threads` threads here and the rest on
/// the other ranks, whose records (as payload strings) go to `on_remote_record`. Stops handing
/// out cases once `stop` reads true.
void Coordinate(const Session& session, const std::vector<long>& pending, int local_threads,
                const std::function<void(long)>& run_local,
                const std::function<void(const std::string&)>& on_remote_record,
                const std::atomic<bool>& stop);

/// Other ranks: asks rank 0 for cases until it has none left; `run_case(k)` returns the
/// record, or nothing when the case was interrupted, upon which this rank stops (its case is
/// left unfinished, for rank 0 to report and a rerun to resume).
void Serve(const Session& session, const std::function<std::optional<std::string>(long)>& run_case);

}  // namespace repmon::experiments::mpi
