#pragma once
// The messages between the ranks of an MPI sweep (docs/cluster.md): JSON
// objects packed as MessagePack (case_dispatch.h), sent as MPI_BYTE over
// MPI_COMM_WORLD. Nothing here blocks: sends are MPI_Isend, kept until they
// complete (two ranks both sending a large message would deadlock in
// MPI_Send), and receiving is a poll (MPI_Iprobe), so each rank's loop
// sleeps between polls instead of spinning in MPI_Recv (Open MPI busy-waits
// there, taking a core from the TBB threads). Only the thread that called
// MPI_Init_thread uses a Channel (MPI_THREAD_FUNNELED).
#include <mpi.h>

#include <list>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

namespace openkrash::mpi {

// Tags: to rank 0 (hello, results and requests, final report) and from it
// (start, cases, stop, done, exit status). MPI keeps the order of the
// messages between two ranks with one tag.
inline constexpr int kTagUp = 1;
inline constexpr int kTagDown = 2;

struct Message {
  int from = -1;
  nlohmann::json body;
};

class Channel {
 public:
  Channel();
  ~Channel();  // completes (or, past a few seconds, cancels) unfinished sends
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  void Send(int to, int tag, const nlohmann::json& body);
  // A message with `tag` (from `from`, or any rank), if one has arrived.
  std::optional<Message> Poll(int tag, int from = MPI_ANY_SOURCE);
  // Waits, polling, for a message with `tag` from `from`.
  Message Wait(int tag, int from);
  // Frees the buffers of completed sends.
  void Progress();
  // Returns once every send has completed.
  void Flush();

 private:
  struct Pending {
    MPI_Request request;
    std::vector<uint8_t> bytes;
  };
  int rank_ = 0, size_ = 1;
  std::list<Pending> sends_;
};

// Sleeps between polls: `Idle()` after a round with nothing to do, the
// pause doubling from 50 us to 2 ms; `Busy()` after one that did something.
class Backoff {
 public:
  void Busy() { us_ = kMin; }
  // The pause to take now (and the next one doubled).
  int Next() {
    const int us = us_;
    us_ = us_ * 2 > kMax ? kMax : us_ * 2;
    return us;
  }
  static constexpr int kMin = 50, kMax = 2000;

 private:
  int us_ = kMin;
};

}  // namespace openkrash::mpi
