#include "mpi_cases.hpp"

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "repmon/error.hpp"
#include "repmon/experiments/parallel.hpp"

#ifdef REPMON_HAVE_MPI
#include <mpi.h>
#endif

namespace repmon::experiments::mpi {

bool Launched() {
#ifdef REPMON_HAVE_MPI
  for (const char* variable :
       {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(variable) != nullptr) return true;
  }
#endif
  return false;
}

#ifdef REPMON_HAVE_MPI

namespace {

constexpr int kTagRequest = 1;  // worker -> 0: the finished case's record ("" for none)
constexpr int kTagCase = 2;     // 0 -> worker: the next case, or -1 when there are no more
// Sent instead of a record by a rank that was stopped by a signal; it asks for nothing more.
// (Records are JSON objects, which never begin with this byte.)
const std::string kStopping = "\x01stopping";

void Check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw InternalError(std::string("MPI: ") + what + " failed");
}

}  // namespace

Session::Session() {
  if (!Launched()) return;
  int provided = 0;
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  active_ = true;
  if (provided < MPI_THREAD_FUNNELED) {
    throw InternalError("MPI: the library does not support MPI_THREAD_FUNNELED");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  if (active_) MPI_Finalize();
}

bool BroadcastReady(const Session& session, bool ok) {
  if (session.size() == 1) return ok;
  int flag = ok ? 1 : 0;
  MPI_Bcast(&flag, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return flag == 1;
}

void Coordinate(const Session& session, const std::vector<long>& pending, int local_threads,
                const std::function<void(long)>& run_local,
                const std::function<void(const std::string&)>& on_remote_record,
                const std::atomic<bool>& stop) {
  std::mutex mutex;
  std::size_t next = 0;
  auto take = [&]() -> long {
    std::lock_guard<std::mutex> lock(mutex);
    if (stop.load() || next >= pending.size()) return -1;
    return pending[next++];
  };
  std::thread local([&]() {
    ParallelFor(std::max(local_threads, 1), local_threads, [&](long) {
      for (long k = take(); k >= 0; k = take()) run_local(k);
    });
  });
  int active = session.size() - 1;
  while (active > 0) {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &arrived, &status);
    if (arrived == 0) {
      // Polling, not blocking, keeps this thread free to notice a stop; cases take far longer
      // than a millisecond, so the latency costs nothing.
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    int length = 0;
    MPI_Get_count(&status, MPI_CHAR, &length);
    std::string record(static_cast<std::size_t>(length), '\0');
    MPI_Recv(record.data(), length, MPI_CHAR, status.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (record == kStopping) {
      --active;
      continue;
    }
    if (!record.empty()) on_remote_record(record);
    long k = take();
    MPI_Send(&k, 1, MPI_LONG, status.MPI_SOURCE, kTagCase, MPI_COMM_WORLD);
    if (k < 0) --active;
  }
  local.join();
}

void Serve(const Session& session,
           const std::function<std::optional<std::string>(long)>& run_case) {
  (void)session;
  std::string record;
  while (true) {
    MPI_Send(record.data(), static_cast<int>(record.size()), MPI_CHAR, 0, kTagRequest,
             MPI_COMM_WORLD);
    long k = -1;
    MPI_Recv(&k, 1, MPI_LONG, 0, kTagCase, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k < 0) return;
    const std::optional<std::string> finished = run_case(k);
    if (!finished) {
      MPI_Send(kStopping.data(), static_cast<int>(kStopping.size()), MPI_CHAR, 0, kTagRequest,
               MPI_COMM_WORLD);
      return;
    }
    record = *finished;
  }
}

#else  // a build without MPI: one process, which is rank 0 of 1

Session::Session() = default;
Session::~Session() = default;

bool BroadcastReady(const Session&, bool ok) {
  return ok;
}

void Coordinate(const Session&, const std::vector<long>& pending, int local_threads,
                const std::function<void(long)>& run_local,
                const std::function<void(const std::string&)>&, const std::atomic<bool>& stop) {
  ParallelFor(static_cast<long>(pending.size()), local_threads, [&](long i) {
    if (!stop.load()) run_local(pending[static_cast<std::size_t>(i)]);
  });
}

void Serve(const Session&, const std::function<std::optional<std::string>(long)>&) {}

#endif

}  // namespace repmon::experiments::mpi
