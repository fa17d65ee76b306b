// The scheduler's table on its own: rows run in order when cycle % divider == offset, each run timed,
// a run over budget counted as an overrun, a row whose stage ends the stream stops the cycle, and a
// sequence's continuations run `offset` cycles after it began.
#include <doctest/doctest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "firmware_like/loop/scheduler.hpp"

using namespace taskrec;

namespace {

// Each now_ns() call advances by `step_ns`: every run of a stage then lasts exactly step_ns.
struct SteppingCounter final : hal::PerfCounter {
  mutable std::int64_t t = 0;
  std::int64_t step_ns = 1000;
  std::int64_t now_ns() const override { return t += step_ns; }
};

struct Probe final : loop::Stage {
  Probe(const char* n, std::vector<std::string>* l, bool e = false) : name(n), log(l), ends(e) {}
  const char* name;
  std::vector<std::string>* log;
  bool ends;
  void run(loop::CycleData& c) override {
    std::string entry = name;
    entry += '@';
    entry += std::to_string(c.cycle);
    log->push_back(entry);
    if (ends) c.ended = true;
  }
};

// Begins a sequence in the cycles listed in `begins` (when the scheduler runs it then).
struct Starter final : loop::Stage {
  Starter(std::vector<std::string>* l, std::vector<std::uint64_t> b) : log(l), begins(std::move(b)) {}
  std::vector<std::string>* log;
  std::vector<std::uint64_t> begins;
  bool began_ = false;
  void run(loop::CycleData& c) override {
    began_ = std::find(begins.begin(), begins.end(), c.cycle) != begins.end();
    log->push_back((began_ ? "begin@" : "first@") + std::to_string(c.cycle));
  }
  bool began() const override { return began_; }
};

}  // namespace

TEST_CASE("scheduler: a sequence's continuations run offset cycles after it began, and it waits for them") {
  std::vector<std::string> log;
  Starter first(&log, {1, 2, 3, 6});  // asks to begin at 1 (taken), 2 and 3 (busy: not run), 6
  Probe second("second", &log), third("third", &log), other("other", &log);
  loop::Scheduler s;
  REQUIRE(s.add("first", &first, 1, 0, 10, true));
  REQUIRE(s.add_after("second", &second, 0, 1, 10, true));
  REQUIRE(s.add_after("third", &third, 0, 2, 10, true));
  REQUIRE(s.add("other", &other, 1, 0, 10, true));
  CHECK_FALSE(s.add_after("bad", &other, 1, 1, 10, true));  // after a continuation
  CHECK_FALSE(s.add_after("bad", &other, 0, 0, 10, true));  // offset 0
  CHECK_FALSE(s.add_after("bad", &other, 9, 1, 10, true));  // no such row
  SteppingCounter perf;
  auto data = std::make_unique<loop::CycleData>();
  for (std::uint64_t k = 0; k < 9; ++k) {
    data->cycle = k;
    s.run(*data, perf);
  }
  const std::vector<std::string> expected = {
      "first@0",  "other@0", "begin@1", "other@1",  "second@2", "other@2", "third@3", "other@3", "first@4",
      "other@4",  "first@5", "other@5", "begin@6",  "other@6",  "second@7", "other@7", "third@8", "other@8"};
  CHECK(log == expected);
  CHECK(s.row(0).timing.count() == 5);
  CHECK(s.row(1).timing.count() == 2);
  CHECK(s.row(2).timing.count() == 2);
  // A continuation of a disabled row is disabled.
  loop::Scheduler d;
  REQUIRE(d.add("first", &first, 1, 0, 10, false));
  REQUIRE(d.add_after("second", &second, 0, 1, 10, true));
  CHECK_FALSE(d.row(1).enabled);
}

TEST_CASE("scheduler: dividers and offsets pick the cycles, rows keep their order, overruns are counted") {
  std::vector<std::string> log;
  Probe a("a", &log), b("b", &log), c("c", &log), off("off", &log);
  loop::Scheduler s;
  REQUIRE(s.add("a", &a, 1, 0, 2, true));    // every cycle; lasts 1 us, budget 2 us
  REQUIRE(s.add("b", &b, 3, 1, 1, true));    // cycles 1, 4, 7; lasts 1 us, budget 1 us: not over
  REQUIRE(s.add("c", &c, 2, 0, 1, false));   // disabled: never runs
  REQUIRE(s.add("off", &off, 4, 3, 1, true));
  CHECK_FALSE(s.add("bad", &a, 2, 2, 1, true));  // offset not below divider
  SteppingCounter perf;
  auto data = std::make_unique<loop::CycleData>();
  for (std::uint64_t k = 0; k < 8; ++k) {
    data->cycle = k;
    s.run(*data, perf);
  }
  const std::vector<std::string> expected = {"a@0", "a@1", "b@1", "a@2", "a@3", "off@3", "a@4", "b@4",
                                             "a@5", "a@6", "a@7", "b@7", "off@7"};
  CHECK(log == expected);
  CHECK(s.row(0).timing.count() == 8);
  CHECK(s.row(1).timing.count() == 3);
  CHECK(s.row(2).timing.count() == 0);
  CHECK(s.overruns() == 0);
  // Slower runs: 1.5 us each, over the 1 us budgets, within a's 2 us.
  perf.step_ns = 1500;  // a run is the difference of two calls: 1.5 us
  data->cycle = 1;
  s.run(*data, perf);
  CHECK(s.row(0).timing.overruns() == 0);  // 1.5 us within 2 us
  CHECK(s.row(1).timing.overruns() == 1);  // 1.5 us over 1 us
}

TEST_CASE("scheduler: a stage that ends the stream stops the cycle after it") {
  std::vector<std::string> log;
  Probe grab("grab", &log, true), after("after", &log);
  loop::Scheduler s;
  REQUIRE(s.add("grab", &grab, 1, 0, 100, true));
  REQUIRE(s.add("after", &after, 1, 0, 100, true));
  SteppingCounter perf;
  auto data = std::make_unique<loop::CycleData>();
  s.run(*data, perf);
  CHECK(log == std::vector<std::string>{"grab@0"});
  CHECK(s.enabled(&after));
}
