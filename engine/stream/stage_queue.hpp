#pragma once
// The link between two stages: a moodycamel blocking queue with one producer and one
// consumer. moodycamel keeps FIFO order only per producer, so each queue has exactly one,
// through its token. An enqueue may allocate a block, so memory is bounded by the pools
// whose handles travel here, not by the queue.
#include <blockingconcurrentqueue.h>

#include <chrono>
#include <functional>
#include <optional>

namespace wt {

template <class T>
class StageQueue {
 public:
  StageQueue() : producer_(queue_), consumer_(queue_) {}
  // The producer stage's thread only.
  void push(T item) { queue_.enqueue(producer_, std::move(item)); }
  // The consumer stage's thread only. Waits for the next item; nullopt when give_up()
  // turns true first (a stop or another stage's failure).
  std::optional<T> pop(const std::function<bool()>& give_up) {
    T item;
    while (!queue_.wait_dequeue_timed(consumer_, item, std::chrono::milliseconds(20)))
      if (give_up()) return std::nullopt;
    return item;
  }

 private:
  moodycamel::BlockingConcurrentQueue<T> queue_;
  moodycamel::ProducerToken producer_;
  moodycamel::ConsumerToken consumer_;
};

}  // namespace wt
