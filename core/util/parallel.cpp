/// @file parallel.cpp
/// The helper threads behind parallel_chunks (parallel.h): one queue of offered loops, each
/// with a number of places left; a free helper takes the front loop's next place (thread id)
/// and runs it. The caller takes its own loop's place 0 and, when done, withdraws the places
/// nobody took and waits only for those taken.
#include "core/util/parallel.h"

#include <condition_variable>
#include <deque>

namespace remesh::detail {
namespace {

struct Offer {
  const std::function<void(int)>* work;
  int places;       // helper places not yet taken
  int next_id = 1;  // thread id of the next place taken
  int running = 0;  // helpers inside work
};

class HelperPool {
 public:
  void run(int helpers, const std::function<void(int)>& work) {
    Offer offer{&work, helpers};
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (static_cast<int>(threads_.size()) < helpers)
        threads_.emplace_back([this] { serve(); });
      offers_.push_back(&offer);
    }
    offered_.notify_all();
    work(0);
    std::unique_lock<std::mutex> lock(mutex_);
    if (offer.places > 0) {
      offer.places = 0;
      offers_.erase(std::find(offers_.begin(), offers_.end(), &offer));
    }
    finished_.wait(lock, [&] { return offer.running == 0; });
  }

 private:
  void serve() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      offered_.wait(lock, [&] { return !offers_.empty(); });
      Offer* offer = offers_.front();
      const int id = offer->next_id++;
      ++offer->running;
      if (--offer->places == 0) offers_.pop_front();
      lock.unlock();
      (*offer->work)(id);
      lock.lock();
      if (--offer->running == 0) finished_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable offered_;
  std::condition_variable finished_;
  std::deque<Offer*> offers_;
  std::vector<std::thread> threads_;  // detached in effect: the pool is never destroyed
};

}  // namespace

void run_on_helpers(int helpers, const std::function<void(int)>& work) {
  if (helpers <= 0) {
    work(0);
    return;
  }
  // Never destroyed: its threads wait on it until the process exits, and a static destructor
  // joining them could run while another thread still offers work.
  static HelperPool* const pool = new HelperPool;
  pool->run(helpers, work);
}

}  // namespace remesh::detail
