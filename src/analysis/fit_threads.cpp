// The fit threads (fit_threads.hpp): jobs on a fixed number of threads, and halves handed over.
#include "fit_threads.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace rwtacho::analysis {

namespace {

/// A half handed over by runBeside(): offered, then run by one thread, then done.
struct Half {
  const std::function<void()>* run = nullptr;
  std::size_t job = 0;  // the job that gave it: the earliest job's half is taken first
  std::thread::id giver;
  bool taken = false;
  bool done = false;
};

struct Pool {
  std::mutex lock;
  std::condition_variable changed;  // a half offered or done, a job ended
  std::vector<Half*> offered;       // not taken yet
  std::size_t next = 0;             // the next job to start
  std::size_t running = 0;          // jobs started and not ended
  std::size_t jobs = 0;
  unsigned threads = 1;
};

thread_local Pool* tPool = nullptr;  // the runJobs() this thread works for
thread_local std::size_t tJob = 0;   // the job this thread runs (or the job of the half it runs)
thread_local double tHelped = 0.0;   // seconds this thread spent on other jobs' halves in its job
std::atomic<std::size_t> gElsewhere{0};
std::atomic<std::size_t> gOffered{0};

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The offered half of the earliest job (the longest by the list's order), taken; nullptr if none.
/// Called with the pool's lock held.
Half* takeEarliest(Pool& p) {
  if (p.offered.empty()) {
    return nullptr;
  }
  auto best = p.offered.begin();
  for (auto it = p.offered.begin(); it != p.offered.end(); ++it) {
    const bool own = (*it)->giver == std::this_thread::get_id();
    const bool bestOwn = (*best)->giver == std::this_thread::get_id();
    if ((*it)->job < (*best)->job || ((*it)->job == (*best)->job && own && !bestOwn)) {
      best = it;
    }
  }
  Half* h = *best;
  p.offered.erase(best);
  h->taken = true;
  return h;
}

/// Runs a taken half with the lock released; marks it done. Returns the seconds it took.
double runHalf(Pool& p, Half& h, std::unique_lock<std::mutex>& held) {
  held.unlock();
  const std::size_t job = tJob;
  tJob = h.job;
  if (h.giver != std::this_thread::get_id()) {
    gElsewhere.fetch_add(1);
  }
  const auto t0 = std::chrono::steady_clock::now();
  (*h.run)();
  const double sec = since(t0);
  tJob = job;
  held.lock();
  h.done = true;
  p.changed.notify_all();
  return sec;
}

void work(Pool& p, const std::function<void(std::size_t)>& job, const std::function<void(std::size_t, double)>& done) {
  Pool* const outer = tPool;
  const std::size_t outerJob = tJob;
  const double outerHelped = tHelped;
  tPool = &p;
  std::unique_lock<std::mutex> held(p.lock);
  for (;;) {
    if (p.next < p.jobs) {
      const std::size_t k = p.next++;
      ++p.running;
      held.unlock();
      tJob = k;
      tHelped = 0.0;
      const auto t0 = std::chrono::steady_clock::now();
      job(k);
      const double sec = since(t0) - tHelped;
      done(k, sec);
      held.lock();
      --p.running;
      p.changed.notify_all();
      continue;
    }
    if (Half* h = takeEarliest(p)) {
      runHalf(p, *h, held);
      continue;
    }
    if (p.running == 0) {
      break;  // every job ended: no half can be offered any more
    }
    p.changed.wait(held);
  }
  held.unlock();
  tPool = outer;
  tJob = outerJob;
  tHelped = outerHelped;
}

}  // namespace

void runJobs(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job,
             const std::function<void(std::size_t, double)>& done) {
  Pool p;
  p.jobs = n;
  p.threads = std::max(threads, 1U);
  // one thread per job at most, and every thread when a job may hand a half over
  const std::size_t extra = n == 0 ? 0 : p.threads - 1;
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < extra; ++t) {
    pool.emplace_back([&] { work(p, job, done); });
  }
  work(p, job, done);
  for (auto& th : pool) {
    th.join();
  }
}

bool besideCanRunElsewhere() { return tPool != nullptr && tPool->threads > 1; }

void runBeside(const std::function<void()>& here, const std::function<void()>& beside) {
  Pool* const p = tPool;
  if (p == nullptr || p->threads < 2) {
    here();
    beside();
    return;
  }
  gOffered.fetch_add(1);
  Half mine;
  mine.run = &beside;
  mine.job = tJob;
  mine.giver = std::this_thread::get_id();
  {
    const std::lock_guard<std::mutex> g(p->lock);
    p->offered.push_back(&mine);
    p->changed.notify_all();
  }
  here();
  std::unique_lock<std::mutex> held(p->lock);
  // until mine is done: run the earliest job's offered half (mine when nobody took it and no
  // earlier job waits for one), else wait for mine
  while (!mine.done) {
    if (Half* h = takeEarliest(*p)) {
      const bool other = h != &mine;
      const double sec = runHalf(*p, *h, held);
      tHelped += other ? sec : 0.0;
      continue;
    }
    p->changed.wait(held);
  }
}

std::size_t halvesRunElsewhere() { return gElsewhere.load(); }

std::size_t halvesOffered() { return gOffered.load(); }

}  // namespace rwtacho::analysis
