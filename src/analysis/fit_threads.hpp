// The fit threads: a list of independent fits (the diagnosis's candidate halves, its whole-log
// refits) run on a fixed number of threads, and a fit inside one of them may hand a second,
// independent half of its own work to a thread that has nothing else to do (runBeside(): the
// jitter fit's cold start beside its warm one, term_common.hpp). The number of threads running
// fits at once never exceeds the number given (RWTACHO_THREADS, or every core): a half handed
// over runs only on one of those threads, or on the thread that gave it when none took it.
// Scheduling only: the caller's halves must be independent and deterministic, so where and in
// which order they run changes no result.
#pragma once

#include <cstddef>
#include <functional>

namespace rwtacho::analysis {

/// Runs job(0), ..., job(n - 1), started in that order (the list is the most expensive first), on
/// `threads` threads, the calling one among them. After job k, done(k, seconds) on the thread that
/// ran it, with the seconds job k took less those its thread spent on other jobs' halves while it
/// waited for one of its own (runBeside()). A thread with no job left to start runs the halves that
/// the running jobs hand over until every job has ended; a thread waiting for a half of its own
/// that another thread runs takes, meanwhile, the half of the earliest job in the list still waiting.
void runJobs(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job,
             const std::function<void(std::size_t, double)>& done);

/// True when this thread runs a job of runJobs() on more than one thread: runBeside() may then run
/// its second half on another thread.
bool besideCanRunElsewhere();

/// Runs `here` on this thread and `beside` wherever a thread is free: inside runJobs() on more than
/// one thread, `beside` is offered to the other threads while `here` runs, and run here after it when
/// none took it; otherwise here(), then beside(). Returns when both have ended.
void runBeside(const std::function<void()>& here, const std::function<void()>& beside);

/// How many halves given to runBeside() ran on another thread than the one that gave them, since
/// the program started (for tests: shows the halves ran side by side).
std::size_t halvesRunElsewhere();

/// How many halves runBeside() offered to the other threads (inside runJobs() on more than one
/// thread), wherever they then ran, since the program started: unlike halvesRunElsewhere(), a
/// count that does not depend on how the threads were scheduled (for tests).
std::size_t halvesOffered();

}  // namespace rwtacho::analysis
