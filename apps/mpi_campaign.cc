#include "apps/mpi_campaign.h"

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>

#include "lib/errors.h"

#ifdef BEARING_CERT_HAVE_MPI
#include <mpi.h>
#endif

namespace bearing_cert::apps {

namespace {

/// A non-negative integer from the environment, or `fallback`.
int EnvInt(const char* primary, const char* secondary, int fallback) {
  for (const char* name : {primary, secondary}) {
    const char* v = std::getenv(name);
    if (!v || !*v) continue;
    char* end = nullptr;
    const long x = std::strtol(v, &end, 10);
    if (*end == '\0' && x >= 0 && x < (1L << 30)) return static_cast<int>(x);
  }
  return fallback;
}

bool Launched() { return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE"); }

/// What failed in a step: 0 nothing, then the kinds main() tells apart.
enum Kind : int { kOk = 0, kInput = 2, kMemory = 3, kInternal = 4 };

[[noreturn]] void Throw(int kind, const std::string& message) {
  if (kind == kInput) throw InputError(message);
  if (kind == kMemory) throw std::bad_alloc();
  throw std::runtime_error(message);
}

template <typename F>
int Capture(const F& step, std::string* message) {
  try {
    step();
    return kOk;
  } catch (const InputError& e) {
    *message = e.what();
    return kInput;
  } catch (const std::bad_alloc&) {
    return kMemory;
  } catch (const std::exception& e) {
    *message = e.what();
    return kInternal;
  }
}

#ifdef BEARING_CERT_HAVE_MPI
/// Waits for a non-blocking operation without spinning a core: the other
/// processes wait while rank 0 runs the falsifier, possibly on the same core.
void Wait(MPI_Request* request) {
  for (;;) {
    int done = 0;
    MPI_Test(request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void Send(const void* data, std::uint64_t bytes, int to) {
  MPI_Request r;
  MPI_Isend(data, static_cast<int>(bytes), MPI_BYTE, to, 0, MPI_COMM_WORLD, &r);
  Wait(&r);
}

void Receive(void* data, std::uint64_t bytes, int from) {
  MPI_Request r;
  MPI_Irecv(data, static_cast<int>(bytes), MPI_BYTE, from, 0, MPI_COMM_WORLD, &r);
  Wait(&r);
}

/// A string of any length, in pieces MPI's int counts can carry.
constexpr std::uint64_t kChunk = 1u << 30;

void SendString(const std::string& s, int to) {
  const std::uint64_t n = s.size();
  Send(&n, sizeof n, to);
  for (std::uint64_t at = 0; at < n; at += kChunk) Send(s.data() + at, std::min(kChunk, n - at), to);
}

std::string ReceiveString(int from) {
  std::uint64_t n = 0;
  Receive(&n, sizeof n, from);
  std::string s(n, '\0');
  for (std::uint64_t at = 0; at < n; at += kChunk) Receive(&s[at], std::min(kChunk, n - at), from);
  return s;
}
#endif

}  // namespace

Launch Launch::FromEnvironment() {
  Launch l;
  l.rank = EnvInt("OMPI_COMM_WORLD_RANK", "PMI_RANK", 0);
  l.size = std::max(1, EnvInt("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", 1));
  l.local_size = std::max(1, EnvInt("OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", 1));
  return l;
}

int DefaultThreads(const Launch& launch) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cpu_set_t set;
  CPU_ZERO(&set);
  const int allowed = sched_getaffinity(0, sizeof set, &set) == 0 ? std::max(1, CPU_COUNT(&set)) : cores;
  if (allowed < cores) return allowed;  // bound (by mpirun, taskset)
  return std::max(1, allowed / launch.local_size);
}

bool ReportsErrors() { return Launch::FromEnvironment().rank == 0; }

bool BuiltWithMpi() {
#ifdef BEARING_CERT_HAVE_MPI
  return true;
#else
  return false;
#endif
}

World::World() {
  if (!Launched()) return;
#ifdef BEARING_CERT_HAVE_MPI
  int provided = 0;
  // Worker threads simulate; only this thread calls MPI.
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  const Launch l = Launch::FromEnvironment();
  if (l.size > 1)
    throw InputError("campaign: started by mpirun with " + std::to_string(l.size) +
                     " processes, but this bearing-cert was built without MPI (each would run the whole "
                     "campaign): run it without mpirun, where it uses all local cores, or rebuild it with "
                     "libopenmpi-dev installed");
#endif
}

World::~World() {
#ifdef BEARING_CERT_HAVE_MPI
  if (initialized_) MPI_Finalize();
#endif
}

void World::Agree(const std::function<void()>& step) {
  std::string message;
  int kind = Capture(step, &message);
  if (size_ == 1) {
    if (kind != kOk) Throw(kind, message);
    return;
  }
#ifdef BEARING_CERT_HAVE_MPI
  // The lowest failing rank, then its kind to all and its message to rank 0.
  int mine = kind != kOk ? rank_ : size_, first = size_;
  MPI_Request r;
  MPI_Iallreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &r);
  Wait(&r);
  if (first == size_) return;
  MPI_Ibcast(&kind, 1, MPI_INT, first, MPI_COMM_WORLD, &r);
  Wait(&r);
  if (first != 0) {
    if (rank_ == first) SendString(message, 0);
    if (rank_ == 0) message = "MPI rank " + std::to_string(first) + ": " + ReceiveString(first);
  }
  Throw(kind, message);
#endif
}

std::vector<std::string> World::Gather(const std::string& local) {
  std::vector<std::string> parts;
  if (rank_ == 0) parts.push_back(local);
#ifdef BEARING_CERT_HAVE_MPI
  if (size_ > 1) {
    if (rank_ == 0)
      for (int from = 1; from < size_; ++from) parts.push_back(ReceiveString(from));
    else
      SendString(local, 0);
  }
#endif
  return parts;
}

int World::OnRankZero(const std::function<int()>& step) {
  int result[2] = {kOk, 0};  // kind, exit status
  std::string message;
  if (rank_ == 0) result[0] = Capture([&] { result[1] = step(); }, &message);
#ifdef BEARING_CERT_HAVE_MPI
  if (size_ > 1) {
    MPI_Request r;
    MPI_Ibcast(result, 2, MPI_INT, 0, MPI_COMM_WORLD, &r);
    Wait(&r);
  }
#endif
  if (result[0] != kOk) Throw(result[0], message);
  return result[1];
}

}  // namespace bearing_cert::apps
