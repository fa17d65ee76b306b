// The `dbn` suite: one filter step (evidence update plus the prediction for the next slice).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include "algo/capacity.hpp"
#include "algo/dbn/filter.hpp"
#include "algo/dbn/learn.hpp"
#include "firmware_like/alloc_counter.hpp"
#include "firmware_like/io/model_config.hpp"
#include "tools/bench/bench.hpp"
#include "tests/support/synthetic_model.hpp"

namespace taskrec::bench {

namespace {

struct Result {
  double ns_per_step = 0;
  double allocations_per_step = 0;
  std::size_t steps = 0;
  // The median of steps timed one by one: on a machine shared with other work the mean counts the time
  // the process was preempted, the median mostly does not.
  double median_ns_per_step = 0;
  bool joint_table = false;  // the step ran on the model's joint transition matrix (joint_table.hpp)
  bool contexts = false;     // the step ran on the model's pair contexts (context_filter.hpp)
};

constexpr std::size_t kTimedOneByOne = 1001;

// Hard evidence drawn from the model's own subtasks, so that the belief moves as in use.
Result measure(const dbn::TaskModel& m, dbn::Engine engine, double seconds, bool joint_table = true) {
  std::mt19937_64 rng(7);
  std::vector<dbn::Evidence> evidence(64);
  std::uniform_int_distribution<std::size_t> pick(0, m.subtasks() - 1);
  for (auto& e : evidence) {
    const std::size_t s = pick(rng);
    e.reset(m.objects(), m.actions());
    e.set_action(m.subtask_action[s]);
    e.set_object(m.subtask_object[s]);
  }
  dbn::FilterOptions options;
  options.joint_table = joint_table;
  dbn::TaskFilter filter(m, engine, options);
  for (int k = 0; k < 3; ++k) filter.update(evidence[static_cast<std::size_t>(k)]);  // warm caches
  using clock = std::chrono::steady_clock;
  Result r;
  r.joint_table = filter.uses_joint_table();
  r.contexts = filter.uses_contexts();
  const std::size_t before = allocation_count();
  const auto start = clock::now();
  auto now = start;
  std::size_t batch = 1;
  while (std::chrono::duration<double>(now - start).count() < seconds) {
    for (std::size_t k = 0; k < batch; ++k) {
      filter.update(evidence[(r.steps + k) % evidence.size()]);
      if (filter.slices() >= 32) filter.reset();
    }
    r.steps += batch;
    batch = std::min<std::size_t>(batch * 2, 4096);
    now = clock::now();
  }
  const std::size_t allocations = allocation_count() - before;
  r.ns_per_step = std::chrono::duration<double, std::nano>(now - start).count() / static_cast<double>(r.steps);
  r.allocations_per_step = static_cast<double>(allocations) / static_cast<double>(r.steps);
  std::vector<double> one(std::min(kTimedOneByOne, r.steps));
  for (std::size_t k = 0; k < one.size(); ++k) {
    const auto a = clock::now();
    filter.update(evidence[k % evidence.size()]);
    if (filter.slices() >= 32) filter.reset();
    one[k] = std::chrono::duration<double, std::nano>(clock::now() - a).count();
  }
  std::nth_element(one.begin(), one.begin() + static_cast<long>(one.size() / 2), one.end());
  r.median_ns_per_step = one[one.size() / 2];
  return r;
}

void report(const Options& o, const std::string& model, std::size_t T, std::size_t S, dbn::Storage storage,
            dbn::Precision precision, dbn::Engine engine, const Result* r, const std::string& note) {
  if (o.json) {
    std::printf("{\"suite\":\"dbn\",\"model\":\"%s\",\"tasks\":%zu,\"subtasks\":%zu,\"engine\":\"%s\",\"storage\":\"%s\","
                "\"precision\":\"%s\",",
                model.c_str(), T, S, dbn::to_string(engine), dbn::to_string(storage), dbn::to_string(precision));
    if (r) {
      std::printf("\"step\":\"%s\",\"ns_per_step\":%.1f,\"allocations_per_step\":%.3g,\"steps\":%zu,"
                  "\"median_ns_per_step\":%.1f}\n",
                  r->contexts ? "contexts" : r->joint_table ? "table" : "factored", r->ns_per_step, r->allocations_per_step, r->steps,
                  r->median_ns_per_step);
    } else {
      std::printf("\"ns_per_step\":null,\"allocations_per_step\":null,\"skipped\":\"%s\"}\n", note.c_str());
    }
    return;
  }
  if (r) {
    std::printf("%-22s %4zu %5zu  %-6s %-6s %-6s %-8s %14.1f %12.3g %10zu %14.1f\n", model.c_str(), T, S,
                dbn::to_string(engine), dbn::to_string(storage), dbn::to_string(precision),
                r->contexts ? "contexts" : r->joint_table ? "table" : "factored", r->ns_per_step, r->allocations_per_step, r->steps,
                r->median_ns_per_step);
  } else {
    std::printf("%-22s %4zu %5zu  %-6s %-6s %-6s %-8s %14s %12s   %s\n", model.c_str(), T, S, dbn::to_string(engine),
                dbn::to_string(storage), dbn::to_string(precision), "-", "-", "-", note.c_str());
  }
  std::fflush(stdout);
}

// The precisions a case is run with: the one `auto` picks (dbn::preferred_precision()), and for the sparse
// models with |S| = 2048 the other one as well, so that the choice can be read off the table.
std::vector<dbn::Precision> precisions_of(const dbn::TaskModel& m) {
  const dbn::Precision chosen = dbn::preferred_precision(m);
  std::vector<dbn::Precision> out{chosen};
  if (m.storage == dbn::Storage::kSparse && m.subtasks() >= 2048) {
    out.push_back(chosen == dbn::Precision::kDouble ? dbn::Precision::kSingle : dbn::Precision::kDouble);
  }
  return out;
}

// The same model with a per-task back-off distribution in its sparse background (random, seeded) and a
// restart every 1000 slices: the rank-one parts of a back-off model, which a step must absorb at the cost
// of O(|T|·|S|).
dbn::TaskModel with_backoff(dbn::TaskModel m, std::uint64_t seed) {
  const std::size_t T = m.tasks(), S = m.subtasks();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  m.subtask_backoff.assign(S * T, 0.0);
  std::vector<double> sum(T, 0.0);
  for (std::size_t k = 0; k < S * T; ++k) sum[k % T] += m.subtask_backoff[k] = u(rng);
  for (std::size_t k = 0; k < S * T; ++k) m.subtask_backoff[k] *= static_cast<double>(S) / sum[k % T];
  m.restart = 0.001;
  return m;
}

}  // namespace

int run_dbn(const Options& o) {
  if (!o.json) {
    std::printf("%-22s %4s %5s  %-6s %-6s %-6s %-8s %14s %12s %10s %14s\n", "model", "|T|", "|S|", "engine", "storage",
                "prec.", "step", "ns/step", "allocs/step", "steps", "median ns");
  }
  io::ModelConfig paper;
  std::string error;
  if (!io::load_model_config(o.model, paper, error)) {
    std::cerr << "taskrec-bench: " << error << "\n";
    return 2;
  }
  // The paper's model as its file learns it, and learned with the Witten-Bell back-off and a restart.
  io::ModelConfig backoff = paper;
  backoff.learn.smoothing = dbn::Smoothing::kWittenBell;
  backoff.learn.backoff_scale = 0.1;
  backoff.learn.restart_rate = 0.001;
  std::vector<dbn::TrainingSequence> seqs;
  for (const auto& ns : backoff.sequences) seqs.push_back(ns.sequence);
  if (dbn::learn_by_counting(seqs, backoff.learn, backoff.model) != Status::kOk) {
    std::cerr << "taskrec-bench: the back-off model of " << o.model << " cannot be learned\n";
    return 2;
  }
  // The same back-off with the second-order chain: its exact step is the ContextFilter's.
  io::ModelConfig order2 = backoff;
  order2.learn.order = 2;
  if (dbn::learn_by_counting(seqs, order2.learn, order2.model) != Status::kOk) {
    std::cerr << "taskrec-bench: the order-2 model of " << o.model << " cannot be learned\n";
    return 2;
  }
  for (const io::ModelConfig* cfg : {&paper, &backoff, &order2}) {
    const bool contexts = cfg == &order2;
    const char* name = cfg == &paper ? "paper" : contexts ? "paper_order2" : "paper_backoff";
    for (dbn::Storage storage : {dbn::Storage::kDense, dbn::Storage::kSparse}) {
      dbn::TaskModel m = cfg->model;
      dbn::convert_storage(m, storage);
      dbn::set_precision(m, dbn::preferred_precision(m));
      // Sparse storage also with the factored step, which the joint table replaces for small models (not
      // for pair contexts, whose exact step is the ContextFilter's, and whose Boyen-Koller is order 1).
      for (bool joint_table : {true, false}) {
        if (!joint_table && (storage == dbn::Storage::kDense || contexts)) continue;
        for (dbn::Engine engine : {dbn::Engine::kExact, dbn::Engine::kBoyenKoller}) {
          if (contexts && engine != dbn::Engine::kExact) continue;
          const Result r = measure(m, engine, o.seconds, joint_table);
          report(o, name, m.tasks(), m.subtasks(), storage, m.precision, engine, &r, "");
        }
      }
    }
  }
  for (std::size_t T : {3, 16, 64}) {
    for (std::size_t S : {30, 256, 2048}) {
      testing::SyntheticSpec spec;
      spec.tasks = T;
      spec.subtasks = S;
      spec.successors = 8;
      spec.seed = 1000 + T * 7 + S;
      const dbn::TaskModel sparse = testing::make_synthetic_model(spec);
      for (dbn::Storage storage : {dbn::Storage::kDense, dbn::Storage::kSparse}) {
        dbn::TaskModel m = sparse;
        std::string note;
        if (storage == dbn::Storage::kDense && dbn::convert_storage(m, storage) != Status::kOk) {
          note = "dense table of " + std::to_string(T * S * S / (1 << 17)) + " MiB exceeds kMaxDenseEntries";
        }
        const std::vector<dbn::Precision> precisions =
            note.empty() ? precisions_of(m) : std::vector<dbn::Precision>{dbn::Precision::kDouble};
        for (dbn::Precision precision : precisions) {
          if (note.empty()) dbn::set_precision(m, precision);
          for (dbn::Engine engine : {dbn::Engine::kExact, dbn::Engine::kBoyenKoller}) {
            if (!note.empty()) {
              report(o, "synthetic", T, S, storage, precision, engine, nullptr, note);
              continue;
            }
            const Result r = measure(m, engine, o.seconds);
            report(o, "synthetic", T, S, storage, precision, engine, &r, "");
          }
        }
      }
      // The back-off parts on the sparse model, in the precisions above.
      if (T == 64 && S == 2048) {
        for (dbn::Precision precision : precisions_of(sparse)) {
          dbn::TaskModel m = with_backoff(sparse, spec.seed);
          dbn::set_precision(m, precision);
          for (dbn::Engine engine : {dbn::Engine::kExact, dbn::Engine::kBoyenKoller}) {
            const Result r = measure(m, engine, o.seconds);
            report(o, "synthetic_backoff", T, S, dbn::Storage::kSparse, precision, engine, &r, "");
          }
        }
      }
    }
  }
  return 0;
}

}  // namespace taskrec::bench
