#pragma once
// Producer -> parallel workers -> in-order consumer, with bounded memory. Reprocessing a recording uses it:
// one thread reads and decodes rows in batches, several threads estimate the batches, and the caller's thread
// takes the results back in the order the rows were read. Each item of work is a pure function of its input,
// so the consumer sees exactly what a sequential loop would produce, whatever the number of workers.
//
// Why a pipeline of our own rather than std::execution: GCC 12's parallel algorithms need TBB (not a project
// dependency), they do not overlap with the reading, and they would hold the whole flight in memory at once.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace rsms::recording {

template <typename In, typename Out>
class OrderedBatchPipeline {
 public:
  // `push` hands one item to the workers; false when the pipeline was cancelled (stop producing).
  using Push = std::function<bool(In&&)>;

  // Runs `produce(push)` on a thread of its own, `work(item)` on `workers` threads (at least one), and
  // `consume(result)` here, in the order the items were pushed. At most `max_in_flight` items (at least one)
  // wait for a worker, and at most as many more are being worked or wait for the consumer. The first exception thrown
  // by any of the three stops the rest and is rethrown here after every thread has been joined.
  static void run(const std::function<void(const Push&)>& produce, const std::function<Out(In&&)>& work,
                  const std::function<void(Out&&)>& consume, unsigned workers, std::size_t max_in_flight) {
    OrderedBatchPipeline pipeline(max_in_flight < 1 ? 1 : max_in_flight);
    pipeline.execute(produce, work, consume, workers < 1 ? 1 : workers);
  }

 private:
  explicit OrderedBatchPipeline(std::size_t max_in_flight) : max_in_flight_(max_in_flight) {}

  void execute(const std::function<void(const Push&)>& produce, const std::function<Out(In&&)>& work,
               const std::function<void(Out&&)>& consume, unsigned workers) {
    std::vector<std::thread> threads;
    // Joins every thread on every way out of here, an exception included.
    struct JoinAll {
      OrderedBatchPipeline& pipeline;
      std::vector<std::thread>& threads;
      ~JoinAll() {
        pipeline.cancel({});
        for (auto& t : threads) t.join();
      }
    } join_all{*this, threads};

    threads.emplace_back([this, &produce] {
      try {
        produce([this](In&& item) { return push(std::move(item)); });
      } catch (...) {
        cancel(std::current_exception());
      }
      const std::lock_guard lock(mutex_);
      produced_all_ = true;
      changed_.notify_all();
    });
    for (unsigned w = 0; w < workers; ++w) {
      threads.emplace_back([this, &work] { work_loop(work); });
    }
    try {
      consume_loop(consume);
    } catch (...) {
      cancel(std::current_exception());
    }
    cancel({});
    for (auto& t : threads) t.join();
    threads.clear();
    if (error_) std::rethrow_exception(error_);
  }

  bool push(In&& item) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return waiting_.size() < max_in_flight_ || cancelled_; });
    if (cancelled_) return false;
    waiting_.emplace(pushed_++, std::move(item));
    changed_.notify_all();
    return true;
  }

  // Items are taken in the order they were pushed, so every item in flight precedes every waiting one: the
  // next item the consumer needs is always in flight or next in line, and the in-flight bound cannot block it.
  void work_loop(const std::function<Out(In&&)>& work) {
    for (;;) {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] {
        return cancelled_ || (!waiting_.empty() && in_flight_ < max_in_flight_) || (produced_all_ && waiting_.empty());
      });
      if (cancelled_ || waiting_.empty()) return;
      auto node = waiting_.extract(waiting_.begin());
      ++in_flight_;
      changed_.notify_all();
      lock.unlock();
      try {
        Out out = work(std::move(node.mapped()));
        lock.lock();
        done_.emplace(node.key(), std::move(out));
        changed_.notify_all();
      } catch (...) {
        cancel(std::current_exception());
        return;
      }
    }
  }

  void consume_loop(const std::function<void(Out&&)>& consume) {
    for (std::size_t next = 0;; ++next) {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this, next] {
        return cancelled_ || done_.count(next) != 0 ||
               (produced_all_ && waiting_.empty() && in_flight_ == 0 && next == pushed_);
      });
      const auto found = done_.find(next);
      if (found == done_.end()) return;  // cancelled, or everything consumed
      Out out = std::move(found->second);
      done_.erase(found);
      --in_flight_;
      changed_.notify_all();
      lock.unlock();
      consume(std::move(out));
    }
  }

  void cancel(std::exception_ptr error) {
    const std::lock_guard lock(mutex_);
    if (error && !error_) error_ = std::move(error);
    cancelled_ = true;
    changed_.notify_all();
  }

  const std::size_t max_in_flight_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::size_t, In> waiting_;  // pushed, not yet taken by a worker (by push order)
  std::map<std::size_t, Out> done_;    // worked, not yet consumed
  std::size_t pushed_ = 0;
  std::size_t in_flight_ = 0;  // taken by a worker and not yet consumed
  bool produced_all_ = false;
  bool cancelled_ = false;
  std::exception_ptr error_;
};

}  // namespace rsms::recording
