// The MPI plugin of undulate::parallel (detail/mpi_job.hpp): the only code that calls MPI. Its C
// interface lends bytes and returns codes; no exception leaves it.
#include "undulate/parallel/detail/mpi_job.hpp"

#include <mpi.h>
#include <omp.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <exception>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "undulate/core/error.hpp"
#include "undulate/io/bytes.hpp"

namespace undulate::parallel {
namespace {

// Messages to the first rank: a thread's request (with its last result or failure), or a rank's
// end; and from it: a task, a stop, the job's exit code.
enum Tag : int { kReady = 1, kResult, kFailed, kFinished, kTask, kStop, kExit };

struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};

void send(int destination, int tag, const std::string& bytes) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, destination, tag,
           MPI_COMM_WORLD);
}

// Polls rather than blocks: OpenMPI's blocking receive spins a core that the evaluating threads
// of the same rank need.
Message receive(int source) {
  MPI_Status status;
  for (int flag = 0;;) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) break;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  Message message{status.MPI_SOURCE, status.MPI_TAG,
                  std::string(static_cast<std::size_t>(size), '\0')};
  MPI_Recv(message.bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return message;
}

// What a thread of the plugin's own throws (a message from another rank that cannot be read: a
// fault of the job itself) ends the whole job with undulate's one line (and MPI's own report),
// not this process alone unannounced. `mpi`, the lock of threads that may be calling MPI, is taken
// first and kept (MPI_THREAD_SERIALIZED): a second failing thread waits there, unheard.
[[noreturn]] void abort_job(const std::exception_ptr& failure, std::mutex* mpi) {
  if (mpi != nullptr) mpi->lock();
  std::string what = "unknown exception";
  try {
    std::rethrow_exception(failure);
  } catch (const std::exception& error) {
    what = error.what();
  } catch (...) {
  }
  std::cerr << "undulate: error: MPI job aborted: " << what << '\n';
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return
}

std::string word(std::uint64_t value) {
  io::ByteWriter out;
  out.count(value);
  return out.take();
}

// The executable's side of a run, called through the C interface.
struct Callbacks {
  UndulateMpiEvaluate* evaluate;
  UndulateMpiDeliver* deliver;
  void* context;
};

// One rank of the job. The first rank knows of the others which have ended (kFinished), with
// their codes.
class Ranks final {
 public:
  Ranks();
  ~Ranks() { MPI_Finalize(); }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  int finish(int code, const std::string& error);

  // A run's end, and for kUndulateMpiRunFailed the message (kept until the next run).
  UndulateMpiRunEnd run(std::size_t count, const unsigned char* skip, const Callbacks& callbacks,
                        UndulateMpiBytes* message) {
    message_.clear();
    const UndulateMpiRunEnd end = root() ? hand_out(count, skip, callbacks) : ask(callbacks);
    *message = {message_.data(), message_.size()};
    return end;
  }

  // What the entry point hands the executable: this rank and its functions (filled there).
  UndulateMpiJob table{};

 private:
  int rank_ = 0;
  int size_ = 1;
  std::vector<bool> finished;
  std::vector<int> codes;
  std::vector<std::string> errors;
  // Requests from threads of the next run, received while this run waited for a slower rank.
  std::deque<Message> next_run;
  std::string message_;

  void record_finished(const Message& message) {
    io::ByteReader in(message.bytes);
    const auto r = static_cast<std::size_t>(message.source);
    codes[r] = static_cast<int>(in.count());
    errors[r] = in.text();
    finished[r] = true;
  }

  // The first rank: a service thread answers the other ranks' threads while this rank's own
  // OpenMP threads take tasks from the same counter. The first failure ends the run: this
  // executable's own (kUndulateMpiRunStopped) or another rank's (kUndulateMpiRunFailed).
  UndulateMpiRunEnd hand_out(std::size_t count, const unsigned char* skip,
                             const Callbacks& callbacks) {
    std::mutex mutex;
    std::size_t next = 0;
    bool stopping = false;
    UndulateMpiRunEnd end = kUndulateMpiRunDone;
    const auto take = [&]() -> std::optional<std::size_t> {
      std::lock_guard lock(mutex);
      while (next < count && skip != nullptr && skip[next] != 0) ++next;
      if (stopping || next == count) return std::nullopt;
      return next++;
    };
    const auto fail = [&](UndulateMpiRunEnd why, std::string message) {
      std::lock_guard lock(mutex);
      if (end == kUndulateMpiRunDone) {
        end = why;
        message_ = std::move(message);
      }
      stopping = true;
    };
    const auto hand = [&](std::size_t index, const char* data, std::size_t size) {
      std::lock_guard lock(mutex);
      if (end != kUndulateMpiRunDone) return;
      if (callbacks.deliver(callbacks.context, index, data, size) != 0) {
        end = kUndulateMpiRunStopped;
        stopping = true;
      }
    };
    const auto serve = [&] {
      const auto size = static_cast<std::size_t>(size_);
      std::vector<std::uint64_t> threads(size, 0), stopped(size, 0);
      const auto done = [&](std::size_t r) {
        return finished[r] || (threads[r] > 0 && stopped[r] == threads[r]);
      };
      std::deque<Message> early = std::exchange(next_run, {});
      for (std::size_t r = 1; r < size;) {
        if (done(r)) {
          ++r;
          continue;
        }
        Message message;
        if (early.empty()) {
          message = receive(MPI_ANY_SOURCE);
        } else {
          message = std::move(early.front());
          early.pop_front();
        }
        const auto source = static_cast<std::size_t>(message.source);
        if (message.tag == kFinished) {  // ended before it asked (e.g. its own input error)
          record_finished(message);
          continue;
        }
        // Every thread of that rank has stopped in this run (a rank sends in order), so this
        // thread asks in the next: it waits for that run rather than taking this one's task.
        if (done(source)) {
          next_run.push_back(std::move(message));
          continue;
        }
        io::ByteReader in(message.bytes);
        threads[source] = in.count();
        if (message.tag == kResult) {
          const std::size_t index = in.count();
          const std::string text = in.text();
          hand(index, text.data(), text.size());
        } else if (message.tag == kFailed) {
          const std::size_t index = in.count();
          fail(kUndulateMpiRunFailed, "rank " + std::to_string(source) + ", task " +
                                          std::to_string(index) + ": " + in.text());
        }
        if (const auto task = take()) {
          send(message.source, kTask, word(*task));
        } else {
          send(message.source, kStop, {});
          ++stopped[source];
        }
      }
    };
    std::thread service([&] {
      if (const auto failure = failure_of(serve)) abort_job(failure, nullptr);  // MPI's one caller
    });
#pragma omp parallel
    while (const auto task = take()) {
      UndulateMpiBytes result{};
      if (callbacks.evaluate(callbacks.context, *task, &result) != 0) {
        fail(kUndulateMpiRunStopped, {});
        break;
      }
      hand(*task, result.data, result.size);  // lent until this thread's next evaluation
    }
    service.join();
    return end;
  }

  // Another rank: each OpenMP thread asks for a task, sending its last result, until stopped.
  static UndulateMpiRunEnd ask(const Callbacks& callbacks) {
    std::mutex mutex;  // MPI_THREAD_SERIALIZED: one thread at a time in MPI
    const auto ask_for_tasks = [&] {
      const auto threads = static_cast<std::uint64_t>(omp_get_num_threads());
      int tag = kReady;
      std::string message = word(threads);
      while (true) {
        Message reply;
        {
          std::lock_guard lock(mutex);
          send(0, tag, message);
          reply = receive(0);
        }
        if (reply.tag != kTask) break;
        io::ByteReader in(reply.bytes);
        const std::size_t index = in.count();
        io::ByteWriter out;
        out.count(threads);
        out.count(index);
        UndulateMpiBytes result{};
        tag = callbacks.evaluate(callbacks.context, index, &result) == 0 ? kResult : kFailed;
        out.text({result.data, result.size});
        message = out.take();
      }
    };
#pragma omp parallel
    if (const auto failure = failure_of(ask_for_tasks)) abort_job(failure, &mutex);
    return kUndulateMpiRunDone;
  }
};

Ranks::Ranks() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  const auto size = static_cast<std::size_t>(size_);
  finished.assign(size, false);
  codes.assign(size, 0);
  errors.assign(size, {});
  if (provided < MPI_THREAD_SERIALIZED) {
    if (root()) std::cerr << "undulate: error: the MPI library lacks MPI_THREAD_SERIALIZED\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

int Ranks::finish(int code, const std::string& error) {
  if (!root()) {
    io::ByteWriter out;
    out.count(static_cast<std::uint64_t>(code));
    out.text(error);
    send(0, kFinished, out.take());
    Message reply;
    do {
      reply = receive(0);
    } while (reply.tag != kExit);
    io::ByteReader in(reply.bytes);
    return static_cast<int>(in.count());
  }
  // Threads that asked in a run this rank left: stopped.
  for (const Message& message : std::exchange(next_run, {})) send(message.source, kStop, {});
  const auto size = static_cast<std::size_t>(size_);
  for (std::size_t r = 1; r < size;) {
    if (finished[r]) {
      ++r;
      continue;
    }
    const Message message = receive(MPI_ANY_SOURCE);
    if (message.tag == kFinished) {
      record_finished(message);
    } else {  // a thread still asking for a task of a run that this rank left
      send(message.source, kStop, {});
    }
  }
  for (std::size_t r = 1; r < size && code == 0; ++r) {
    if (codes[r] == 0) continue;
    code = codes[r];
    if (!errors[r].empty()) std::cerr << errors[r] << " (rank " << r << ")\n";
  }
  for (int r = 1; r < size_; ++r) send(r, kExit, word(static_cast<std::uint64_t>(code)));
  return code;
}

}  // namespace
}  // namespace undulate::parallel

namespace {

using undulate::parallel::Ranks;

// The C interface: what the plugin's own code throws is its message.
UndulateMpiBytes lent(const std::string& text) {
  return {text.data(), text.size()};
}

UndulateMpiRunEnd run_job(void* job, std::size_t count, const unsigned char* skip,
                          UndulateMpiEvaluate* evaluate, UndulateMpiDeliver* deliver, void* context,
                          UndulateMpiBytes* message) {
  thread_local std::string failure;
  try {
    return static_cast<Ranks*>(job)->run(count, skip, {evaluate, deliver, context}, message);
  } catch (const std::exception& error) {
    failure = error.what();
  } catch (...) {
    failure = "unknown exception";
  }
  *message = lent(failure);
  return kUndulateMpiRunFailed;
}

int finish_job(void* job, int code, const char* error) {
  try {
    return static_cast<Ranks*>(job)->finish(code, error);
  } catch (const std::exception& failure) {
    std::cerr << "undulate: error: " << failure.what() << '\n';
  } catch (...) {
    std::cerr << "undulate: error: leaving the MPI job failed\n";
  }
  return code == 0 ? 1 : code;
}

void leave_job(void* job) {
  delete static_cast<Ranks*>(job);
}

}  // namespace

extern "C" UndulateMpiJob* UNDULATE_MPI_JOIN(UndulateMpiBytes* message) {
  thread_local std::string failure;
  try {
    auto* ranks = new Ranks();
    ranks->table = {ranks, ranks->rank(), ranks->size(), run_job, finish_job, leave_job};
    return &ranks->table;
  } catch (const std::exception& error) {
    failure = error.what();
  } catch (...) {
    failure = "unknown exception";
  }
  *message = lent(failure);
  return nullptr;
}
