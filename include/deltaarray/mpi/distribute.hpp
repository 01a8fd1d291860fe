#pragma once
/// @file
/// distributedFor(): parallelFor() over the ranks of an MPI communicator, each rank running
/// its share on its own threads, the results gathered in job order.
///
/// Jobs [0, n) are split in contiguous blocks, rank r taking
/// [r n / size, (r + 1) n / size) (blockOf()); a rank runs its block with parallelFor() on
/// `threads` threads; the results are serialised (serialize.hpp), gathered in rank order
/// (which is job order) and read back on the root or on every rank. A job's result depends
/// only on its index (parallelFor()'s contract: every random draw derived from the index), so
/// the gathered results are bit-identical to a single process's whatever the number of ranks
/// and threads per rank.
///
/// Collective: every rank of the communicator must call it, from one thread (the MPI library
/// needs MPI_THREAD_FUNNELED at least; the worker threads never call MPI). It never leaves
/// some ranks waiting for others: before the work, the ranks compare the job count and a
/// fingerprint of the job list and, when any differs, every rank throws JobListMismatch naming
/// the ranks and what differed; after the work, the ranks agree on whether any job threw, and
/// if one did every rank throws RankFailure with the failed ranks' messages; likewise, when
/// Ctrl-C reached a rank, every rank throws Interrupted.

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cstdint>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/interrupt.hpp"
#include "deltaarray/core/parallel.hpp"
#include "deltaarray/mpi/serialize.hpp"

namespace deltaarray::mpi {

/// Marks an error that every rank of the communicator throws together (after a collective
/// agreed on it): a program may unwind and MPI_Finalize normally. Any other exception may
/// have been thrown on one rank only, and only MPI_Abort then ends the others.
class CollectiveError {
 public:
  virtual ~CollectiveError() = default;
};

/// The ranks disagree on the job list of a collective call (its size or fingerprint), e.g.
/// they were started with different seeds. Thrown on every rank.
class JobListMismatch : public invalid_argument, public CollectiveError {
 public:
  using invalid_argument::invalid_argument;
};

/// A job threw on some rank; thrown on every rank, naming the failed ranks and their errors.
class RankFailure : public std::runtime_error, public CollectiveError {
 public:
  using std::runtime_error::runtime_error;
};

/// Ctrl-C reached a rank during a collective call (core/interrupt.hpp): that rank stopped
/// before its next job and, once the ranks agreed that one was interrupted, every rank throws
/// this (naming the interrupted ranks), so the program ends alike on all of them.
class Interrupted : public interrupted_error, public CollectiveError {
 public:
  using interrupted_error::interrupted_error;
};

/// True when @p e was thrown on every rank together (JobListMismatch, RankFailure,
/// Interrupted).
inline bool isCollective(const std::exception& e) {
  return dynamic_cast<const CollectiveError*>(&e) != nullptr;
}

/// Where the results of a collective call end up.
enum class Gather {
  kRoot,  ///< on the root only (the others get an empty vector): least traffic
  kAll    ///< on every rank: a program whose next step depends on them runs on every rank
};

/// How distributedFor() runs.
struct DistributeOptions {
  unsigned threads = 0;                  ///< threads per rank; 0: hardwareThreads()
  ProgressReporter* progress = nullptr;  ///< advanced on the root only (see distributedFor())
  Gather gather = Gather::kAll;
  int root = 0;  ///< the rank that gathers with Gather::kRoot and reports progress
};

/// The rank of @p comm.
inline int rankOf(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}
/// The number of ranks of @p comm.
inline int sizeOf(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

/// The jobs [first, last) of rank @p rank of @p size for @p n jobs: contiguous blocks whose
/// sizes differ by at most one, in rank order (n < size leaves the last ranks empty).
/// @throws invalid_argument for n < 0, size < 1 or a rank outside [0, size).
inline std::pair<long, long> blockOf(long n, int size, int rank) {
  DELTAARRAY_CHECK(n >= 0 && size >= 1 && rank >= 0 && rank < size,
                   "deltaarray::mpi::blockOf: expected n >= 0 and 0 <= rank < size, got n = "
                       << n << ", rank " << rank << " of " << size);
  const auto share = [&](int r) {
    // n * r / size without overflow for any n: q r + (m r) / size with n = q size + m.
    const long q = n / size, m = n % size;
    return q * r + (m * r) / size;
  };
  return {share(rank), share(rank + 1)};
}

namespace detail {

inline std::string hex(std::uint64_t v) {
  std::ostringstream os;
  os << "0x" << std::hex << v;
  return os.str();
}

/// Every rank's @p mine, in rank order (MPI_Allgather).
template <typename T>
std::vector<T> allgather(MPI_Comm comm, const T& mine) {
  std::vector<T> all(static_cast<std::size_t>(sizeOf(comm)));
  MPI_Allgather(&mine, static_cast<int>(sizeof(T)), MPI_BYTE, all.data(),
                static_cast<int>(sizeof(T)), MPI_BYTE, comm);
  return all;
}

/// Every rank's string, in rank order.
inline std::vector<std::string> allgatherStrings(MPI_Comm comm, const std::string& mine) {
  const auto lengths = allgather<int>(
      comm, static_cast<int>(std::min<std::size_t>(mine.size(), 1 << 16)));  // messages: 64 KiB
  std::vector<int> displs(lengths.size(), 0);
  int total = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    displs[r] = total;
    total += lengths[r];
  }
  std::vector<char> all(static_cast<std::size_t>(std::max(total, 1)));
  MPI_Allgatherv(mine.data(), lengths[static_cast<std::size_t>(rankOf(comm))], MPI_CHAR, all.data(),
                 lengths.data(), displs.data(), MPI_CHAR, comm);
  std::vector<std::string> out;
  for (std::size_t r = 0; r < lengths.size(); ++r)
    out.emplace_back(all.data() + displs[r], static_cast<std::size_t>(lengths[r]));
  return out;
}

}  // namespace detail

/// Checks that every rank of @p comm built the same list (collective: every rank calls it).
/// Each rank passes the list's length @p n and its @p fingerprint (mpi::fingerprint of its
/// serialised items). @p items and @p list name them in the message ("jobs" of a "job list"
/// by default; a program that checks its command line passes "arguments" and "command line").
/// @throws JobListMismatch on every rank unless all agree, naming each rank that differs, its
///   length and fingerprint against rank 0's, and the rank that throws.
inline void checkAgreement(MPI_Comm comm, const std::string& where, long n,
                           std::uint64_t fingerprint, const char* items = "jobs",
                           const char* list = "job list (same seed, sizes and options)") {
  struct Claim {
    std::int64_t n;
    std::uint64_t fingerprint;
  };
  const Claim mine{static_cast<std::int64_t>(n), fingerprint};
  const std::vector<Claim> all = detail::allgather(comm, mine);
  std::ostringstream diff;
  for (std::size_t r = 1; r < all.size(); ++r) {
    if (all[r].n == all[0].n && all[r].fingerprint == all[0].fingerprint) continue;
    diff << (diff.tellp() > 0 ? "; " : "") << "rank " << r << " has " << all[r].n << ' ' << items
         << " (fingerprint " << detail::hex(all[r].fingerprint) << ") where rank 0 has " << all[0].n
         << " (fingerprint " << detail::hex(all[0].fingerprint) << ")"
         << (all[r].n == all[0].n ? std::string(": same size, different ") + items
                                  : std::string(": different sizes"));
  }
  if (diff.tellp() > 0)
    throw JobListMismatch(where + ": the " + std::to_string(all.size()) +
                          " ranks must build the same " + list + ", got " + diff.str() +
                          " (this is rank " + std::to_string(rankOf(comm)) + ")");
}

namespace detail {

/// Throws RankFailure on every rank if any rank's @p error is non-empty, else Interrupted on
/// every rank if any rank was @p interrupted.
inline void checkFailures(MPI_Comm comm, const char* where, long n, const std::string& error,
                          bool interrupted = false) {
  constexpr int kFailedBit = 1;
  constexpr int kInterruptedBit = 2;
  int failed = (error.empty() ? 0 : kFailedBit) | (interrupted ? kInterruptedBit : 0);
  int anyFailed = 0;
  // The first collective after the work: a rank that finished its share early waits here
  // for the slowest. MPI_Allreduce would spin a core while it waits (Open MPI polls), taking
  // it from the ranks still working when ranks share cores; polling a non-blocking
  // reduction with a short sleep leaves it to them and costs at most a millisecond.
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Iallreduce(&failed, &anyFailed, 1, MPI_INT, MPI_BOR, comm, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  if (anyFailed == 0) return;
  if ((anyFailed & kFailedBit) == 0) {
    const std::vector<int> stopped = allgather<int>(comm, interrupted ? 1 : 0);
    std::ostringstream os;
    os << where << ": " << kInterrupted << " on rank";
    const char* separator = " ";
    for (std::size_t r = 0; r < stopped.size(); ++r)
      if (stopped[r] != 0) {
        os << separator << r;
        separator = ", ";
      }
    os << " (this is rank " << rankOf(comm) << ")";
    throw Interrupted(os.str());
  }
  const std::vector<std::string> errors = allgatherStrings(comm, error);
  std::ostringstream os;
  os << where << ": a job of the " << n << " failed; ";
  bool first = true;
  for (std::size_t r = 0; r < errors.size(); ++r) {
    if (errors[r].empty()) continue;
    os << (first ? "" : "; ") << "rank " << r << ": " << errors[r];
    first = false;
  }
  os << " (this is rank " << rankOf(comm) << ")";
  throw RankFailure(os.str());
}

}  // namespace detail

/// Runs `job(i, thread)` (returning a serialisable Result) for every i in [0, n) across the
/// ranks of @p comm and returns the results in job order (on every rank, or on the root only
/// with Gather::kRoot; an empty vector elsewhere).
///
/// @param where the caller's name, first word of every error message.
/// @param fingerprint of the job list (e.g. fingerprint() of a ByteWriter the caller filled
///   with each job's inputs); the ranks must agree on it and on @p n.
/// @param options threads per rank, progress (advanced on the root, by the jobs the root
///   finished scaled to the whole list, so its estimate covers every rank: they run at
///   about the same pace), gather mode and root.
/// @throws JobListMismatch (every rank) when the ranks disagree on n or the fingerprint;
///   RankFailure (every rank) when a job threw on any rank; Interrupted (every rank) when
///   Ctrl-C reached any rank (core/interrupt.hpp: that rank stops before its next job, the
///   others finish their share unless it reached them too); invalid_argument for n < 0 or a
///   root outside the communicator (the same on every rank).
template <typename Result, typename Job>
std::vector<Result> distributedFor(MPI_Comm comm, const char* where, long n,
                                   std::uint64_t fingerprint, const DistributeOptions& options,
                                   Job&& job) {
  const int size = sizeOf(comm), rank = rankOf(comm);
  // The ranks agree first (on the options too), so that a check below throws on all or none.
  ByteWriter claim;
  claim.put(fingerprint);
  claim.put(options.root);
  claim.put(options.gather);
  checkAgreement(comm, where, n, mpi::fingerprint(claim));
  DELTAARRAY_CHECK(n >= 0, where << ": the job count must be >= 0, got " << n);
  DELTAARRAY_CHECK(options.root >= 0 && options.root < size,
                   where << ": root must be a rank in [0, " << size << "), got " << options.root);

  // This rank's share, on its threads.
  // (Not a structured binding: C++17 lets no lambda capture one; clang refuses, g++ allows.)
  const auto block = blockOf(n, size, rank);
  const long first = block.first, mine = block.second - block.first;
  std::vector<Result> local(static_cast<std::size_t>(mine));
  ProgressReporter* progress = rank == options.root ? options.progress : nullptr;
  std::atomic<long> finished{0};
  std::string error;
  bool interrupted = false;
  try {
    parallelFor(mine, {options.threads, nullptr}, [&](long k, unsigned thread) {
      throwIfInterrupted(where);  // Ctrl-C: this rank stops; the ranks agree below
      local[static_cast<std::size_t>(k)] = job(first + k, thread);
      if (progress) {  // job c of mine stands for jobs [c n / mine, (c + 1) n / mine)
        const auto [from, to] =
            blockOf(n, static_cast<int>(mine), static_cast<int>(finished.fetch_add(1)));
        progress->advance(to - from);
      }
    });
  } catch (const interrupted_error&) {
    interrupted = true;
  } catch (const std::exception& e) {
    error = e.what();
    if (error.empty()) error = "an exception with an empty message";
  } catch (...) {
    error = "an exception not derived from std::exception";
  }
  detail::checkFailures(comm, where, n, error, interrupted);
  if (progress && mine == 0 && n > 0) progress->advance(n);

  // Gather the serialised shares in rank order.
  ByteWriter w;
  for (const Result& r : local)
    w.put(r);
  local.clear();
  const std::size_t bytes = w.buffer().size();
  const auto sizes = detail::allgather<std::uint64_t>(comm, static_cast<std::uint64_t>(bytes));
  std::uint64_t total = 0;
  for (std::uint64_t s : sizes)
    total += s;
  // MPI counts are int: a gather of 2 GiB or more is refused on every rank alike.
  if (total > static_cast<std::uint64_t>(INT_MAX))
    throw RankFailure(std::string(where) + ": the gathered results take " + std::to_string(total) +
                      " bytes, more than one MPI gather carries (" + std::to_string(INT_MAX) +
                      "); gather fewer jobs per call, or keep fewer records");
  std::vector<int> counts(sizes.size()), displs(sizes.size());
  int offset = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    counts[r] = static_cast<int>(sizes[r]);
    displs[r] = offset;
    offset += counts[r];
  }
  const bool receives = options.gather == Gather::kAll || rank == options.root;
  std::vector<unsigned char> all(receives ? std::max<std::size_t>(total, 1) : 1);
  if (options.gather == Gather::kAll)
    MPI_Allgatherv(w.buffer().data(), static_cast<int>(bytes), MPI_BYTE, all.data(), counts.data(),
                   displs.data(), MPI_BYTE, comm);
  else
    MPI_Gatherv(w.buffer().data(), static_cast<int>(bytes), MPI_BYTE, all.data(), counts.data(),
                displs.data(), MPI_BYTE, options.root, comm);
  if (!receives) return {};
  std::vector<Result> out(static_cast<std::size_t>(n));
  ByteReader reader(all.data(), static_cast<std::size_t>(total));
  for (Result& r : out)
    reader.get(r);
  DELTAARRAY_CHECK(reader.remaining() == 0, where << ": " << reader.remaining()
                                                  << " bytes were left after reading " << n
                                                  << " results (a Serializer reads less than "
                                                     "it writes)");
  return out;
}

}  // namespace deltaarray::mpi
