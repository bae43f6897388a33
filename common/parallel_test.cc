#include "common/parallel.h"

#include <catch2/catch.hpp>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

using namespace skiskill;

TEST_CASE("ParallelFor runs every index once, on up to the jobs asked", "[common]") {
  for (int jobs : {0, 1, 3, 64}) {
    std::mutex mutex;
    std::multiset<int> ran;
    std::set<std::thread::id> threads;
    ParallelFor(50, jobs, [&](int i) {
      std::lock_guard<std::mutex> lock(mutex);
      ran.insert(i);
      threads.insert(std::this_thread::get_id());
    });
    CHECK(ran.size() == 50);
    for (int i = 0; i < 50; ++i) CHECK(ran.count(i) == 1);
    CHECK(static_cast<int>(threads.size()) <= std::min(JobsOrCores(jobs), 50));
  }
  int calls = 0;
  ParallelFor(0, 4, [&](int) { ++calls; });
  CHECK(calls == 0);
  CHECK(JobsOrCores(5) == 5);
  CHECK(JobsOrCores(0) >= 1);
}

TEST_CASE("ParallelFor finishes every index, then rethrows the lowest index's exception",
          "[common]") {
  for (int jobs : {1, 4}) {
    std::mutex mutex;
    int ran = 0;
    try {
      ParallelFor(20, jobs, [&](int i) {
        {
          std::lock_guard<std::mutex> lock(mutex);
          ++ran;
        }
        if (i == 7 || i == 3 || i == 15) throw std::runtime_error("index " + std::to_string(i));
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "index 3");
    }
    CHECK(ran == 20);
  }
}
