// The one thread pool of the pipeline: `run`'s skiers and `sweep`'s cells.
#pragma once

#include <functional>

namespace skiskill {

// `jobs` when positive, else the number of cores (at least 1).
int JobsOrCores(int jobs);

// Runs fn(i) for every i in [0, n) on min(JobsOrCores(jobs), n) threads, each taking the next index
// in turn. Every index runs even when some throw; when all are done, the exception of the lowest
// index that threw is rethrown (the same one whatever the thread count).
void ParallelFor(int n, int jobs, const std::function<void(int)>& fn);

}  // namespace skiskill
