// Shards and their merge (validation_part.hpp), and runs shared among processes
// (distribution.hpp): what one process would have computed, bit for bit; bad merges refused
// with the part and field named.
#include "pneumo/validate/validation_part.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/validate/validation.hpp"
#include "pneumo/validate/validation_json.hpp"
#include "parallel_tasks.hpp"
#include "support/test_dir.hpp"

namespace pneumo::validate {
namespace {

using ::testing::HasSubstr;

Scenario ShortScenario() {
  using model::Segment;
  Scenario s;
  s.gains = model::ReadGains(PNEUMO_SOURCE_DIR "/data/gains_hand_tuned.json");
  s.trajectory = model::Trajectory(-0.05, {{Segment::Kind::kHold, 0.2, 0.0},
                                           {Segment::Kind::kMove, 0.5, 0.05},
                                           {Segment::Kind::kHold, 0.6, 0.0}});
  return s;
}

SamplingOptions Sampling(std::uint64_t seed = 7) {
  return {.random_runs = 20, .seed = seed, .method = SamplingMethod::kLatinHypercube, .include_corners = false};
}

// Shard K of N of `scenario` written to DIR/part_K.json (as `pneumo validate --shard` does).
std::string WritePart(const std::filesystem::path& dir, Scenario scenario, const Spec& spec,
                      const SamplingOptions& sampling, Shard shard, const std::string& name = "") {
  scenario.metrics.sliding_band_m_s = spec.sliding_band_m_s;
  const SamplePlan plan(scenario.box, sampling);
  MonteCarloOptions mc;
  const MonteCarloResult runs = RunShard(scenario, plan, shard, mc);
  const std::string path =
      (dir / (name.empty() ? "part_" + std::to_string(shard.index) + ".json" : name)).string();
  model::WriteFileAtomically(path, PartToJson(PartSetup(scenario, spec, sampling, "test box", "test trajectory"),
                                              "gains.json", shard, runs).dump());
  return path;
}

nlohmann::json MergedBlock(const std::vector<std::string>& paths, const model::Gains& gains) {
  std::vector<ValidationPart> parts;
  for (const std::string& p : paths) parts.push_back(ReadPart(p));
  const PartsSetup setup = SetupOfParts(parts, gains, "gains.json");
  const SamplePlan plan(setup.scenario.box, setup.sampling);
  ValidationOptions o;
  o.sampling = setup.sampling;
  const ValidationResult r = Conclude(setup.scenario, plan, MergeParts(parts, plan), setup.spec, o);
  return ValidationBlock(r, setup.spec, setup.box_source);
}

std::string MergeError(const std::vector<std::string>& paths, const model::Gains& gains) {
  try {
    MergedBlock(paths, gains);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(Shards, ParseShardTakesKOfNAndRefusesTheRest) {
  EXPECT_EQ(ParseShard("2/5").index, 2u);
  EXPECT_EQ(ParseShard("2/5").count, 5u);
  EXPECT_EQ(ParseShard("0/1").count, 1u);
  for (const char* bad : {"5/5", "1/0", "-1/3", "1", "/3", "1/", "a/3", "1/3/4", " 1/3", "1/99999999999"})
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
}

TEST(Shards, RunShardRunsExactlyTheIndicesCongruentToK) {
  const Scenario s = ShortScenario();
  const SamplePlan plan(s.box, Sampling());  // 21 samples
  const MonteCarloResult r = RunShard(s, plan, {.index = 2, .count = 4}, {});
  ASSERT_EQ(r.runs.size(), 5u);  // 2, 6, 10, 14, 18
  for (std::size_t j = 0; j < r.runs.size(); ++j) EXPECT_EQ(r.runs[j].sample.index, 2 + 4 * j);
  EXPECT_TRUE(RunShard(s, plan, {.index = 30, .count = 31}, {}).runs.empty());
}

TEST(Shards, ThreeMergedShardsGiveTheValidationBlockOfOneProcessBitForBit) {
  const auto dir = test::FreshTestDir("shards");
  const Scenario s = ShortScenario();
  const Spec spec = DefaultSpec();
  ValidationOptions o;
  o.sampling = Sampling();
  o.threads = 3;  // the block records the threads that ran: the three shards' one each
  const nlohmann::json one = ValidationBlock(Validate(s, spec, o), spec, "test box");
  // In another order than the shards': merged by sample index, not by arrival.
  const std::vector<std::string> parts = {WritePart(dir, s, spec, o.sampling, {2, 3}),
                                          WritePart(dir, s, spec, o.sampling, {0, 3}),
                                          WritePart(dir, s, spec, o.sampling, {1, 3})};
  const nlohmann::json merged = MergedBlock(parts, s.gains);
  EXPECT_EQ(merged.dump(), one.dump());
  EXPECT_EQ(merged.at("runs"), 21);
}

TEST(Shards, APartReadsBackEveryDoubleBitForBitAndNonFiniteOnes) {
  const auto dir = test::FreshTestDir("shards");
  const Scenario s = ShortScenario();
  const SamplingOptions sampling = Sampling();
  const SamplePlan plan(s.box, sampling);
  MonteCarloResult runs;
  runs.threads = 1;
  const double values[] = {0.1, 1.0 / 3.0, std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(), -0.0, 5e-324 * 3,
                           std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(), 2.5e-7};
  for (std::size_t i = 0; i < plan.size(); ++i) {
    RunRecord r{plan.At(i), {}};
    r.result.metrics.max_error_m = values[i % 10];
    r.result.metrics.du_rms_V = values[(i + 3) % 10] * 1.000000000000001;
    r.result.metrics.samples = 1000 + i;
    r.result.stopped_at_end_stop = i % 2 == 1;
    runs.runs.push_back(r);
  }
  const std::string path = (dir / "part.json").string();
  model::WriteFileAtomically(path, PartToJson(PartSetup(s, DefaultSpec(), sampling, "b", "t"), "g.json", {0, 1},
                                              runs).dump());
  const ValidationPart part = ReadPart(path);
  ASSERT_EQ(part.results.size(), plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    EXPECT_EQ(part.indices[i], i);
    const Metrics& a = runs.runs[i].result.metrics;
    const Metrics& b = part.results[i].metrics;
    EXPECT_EQ(std::memcmp(&a.max_error_m, &b.max_error_m, sizeof(double)), 0) << i;
    EXPECT_EQ(std::memcmp(&a.du_rms_V, &b.du_rms_V, sizeof(double)), 0) << i;
    EXPECT_EQ(b.samples, 1000 + i);
    EXPECT_EQ(part.results[i].stopped_at_end_stop, i % 2 == 1);
  }
}

TEST(Shards, MergeRefusesMissingDuplicateAndForeignShards) {
  const auto dir = test::FreshTestDir("shards");
  const Scenario s = ShortScenario();
  const Spec spec = DefaultSpec();
  const SamplingOptions sampling = Sampling();
  const std::string p0 = WritePart(dir, s, spec, sampling, {0, 3}), p1 = WritePart(dir, s, spec, sampling, {1, 3}),
                    p2 = WritePart(dir, s, spec, sampling, {2, 3});
  EXPECT_THAT(MergeError({p0, p2}, s.gains), HasSubstr("1 of 3 shards missing: 1/3"));
  const std::string again = WritePart(dir, s, spec, sampling, {1, 3}, "again.json");
  EXPECT_THAT(MergeError({p0, p1, again, p2}, s.gains), HasSubstr("again.json: /shard: shard 1/3 twice"));
  const std::string of_two = WritePart(dir, s, spec, sampling, {1, 2}, "of_two.json");
  EXPECT_THAT(MergeError({p0, of_two, p2}, s.gains), HasSubstr("of_two.json: /shard/count: shard 1/2"));
}

TEST(Shards, MergeRefusesPartsOfAnotherGainsSpecSeedRunsSamplingPlantOrBox) {
  const auto dir = test::FreshTestDir("shards");
  const Scenario s = ShortScenario();
  const Spec spec = DefaultSpec();
  const SamplingOptions sampling = Sampling();
  const std::string p0 = WritePart(dir, s, spec, sampling, {0, 2}), p1 = WritePart(dir, s, spec, sampling, {1, 2});
  EXPECT_EQ(MergeError({p0, p1}, s.gains), "no error");

  model::Gains edited = s.gains;
  edited.controller.alpha_m *= 1.01;
  EXPECT_THAT(MergeError({p0, p1}, edited), HasSubstr("/setup/binds: the parts ran other gains than gains.json"));
  Scenario other_gains = s;
  other_gains.gains = edited;
  const std::string g = WritePart(dir, other_gains, spec, sampling, {1, 2}, "gains.json");
  EXPECT_THAT(MergeError({p0, g}, s.gains), HasSubstr("gains.json: /setup/binds:"));

  Spec tighter = spec;
  tighter.rules[0].max = *tighter.rules[0].max / 2;
  EXPECT_THAT(MergeError({p0, WritePart(dir, s, tighter, sampling, {1, 2}, "spec.json")}, s.gains),
              HasSubstr("spec.json: /setup/spec:"));
  EXPECT_THAT(MergeError({p0, WritePart(dir, s, spec, Sampling(8), {1, 2}, "seed.json")}, s.gains),
              HasSubstr("seed.json: /setup/seed: 8 differs from"));
  SamplingOptions more = sampling;
  more.random_runs = 21;
  EXPECT_THAT(MergeError({p0, WritePart(dir, s, spec, more, {1, 2}, "runs.json")}, s.gains),
              HasSubstr("runs.json: /setup/runs: 22 differs from"));
  SamplingOptions uniform = sampling;
  uniform.method = SamplingMethod::kUniform;
  EXPECT_THAT(MergeError({p0, WritePart(dir, s, spec, uniform, {1, 2}, "uniform.json")}, s.gains),
              HasSubstr("uniform.json: /setup/sampling:"));
  Scenario wider = s;
  wider.box.mass_rel *= 1.5;
  EXPECT_THAT(MergeError({p0, WritePart(dir, wider, spec, sampling, {1, 2}, "box.json")}, s.gains),
              HasSubstr("box.json: /setup/box:"));
  // A rig part (its setup is what matters: the rows are the model's).
  Scenario rig = s;
  rig.plant = PlantKind::kRig;
  const std::string rig_part = (dir / "rig.json").string();
  model::WriteFileAtomically(rig_part, PartToJson(PartSetup(rig, spec, sampling, "test box", "test trajectory"),
                                                  "gains.json", {1, 2}, MonteCarloResult{}).dump());
  EXPECT_THAT(MergeError({p0, rig_part}, s.gains), HasSubstr("rig.json: /setup/plant: \"rig\" differs from"));
}

TEST(Shards, ReadPartNamesTheFieldOfAnEditedPart) {
  const auto dir = test::FreshTestDir("shards");
  const Scenario s = ShortScenario();
  const std::string p0 = WritePart(dir, s, DefaultSpec(), Sampling(), {0, 2});
  const std::string p1 = WritePart(dir, s, DefaultSpec(), Sampling(), {1, 2});
  const nlohmann::json good = model::ReadJsonFile(p1);
  const auto edited = [&](const std::string& name, auto edit) {
    nlohmann::json j = good;
    edit(&j);
    const std::string path = (dir / name).string();
    model::WriteFileAtomically(path, j.dump());
    return path;
  };
  const auto read_error = [](const std::string& path) {
    try {
      ReadPart(path);
    } catch (const model::FormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(read_error(edited("schema.json", [](nlohmann::json* j) { (*j)["schema"] = "pneumo.gains/1"; })),
              HasSubstr("schema.json: /schema: expected \"pneumo.validate_part/1\""));
  EXPECT_THAT(read_error(edited("value.json", [](nlohmann::json* j) { (*j)["results"][2][3] = "big"; })),
              HasSubstr("value.json: /results/2/3: expected a number"));
  EXPECT_THAT(read_error(edited("short.json", [](nlohmann::json* j) { (*j)["results"][0].erase(4); })),
              HasSubstr("short.json: /results/0: expected an array of 13 values"));
  EXPECT_THAT(read_error(edited("shard.json", [](nlohmann::json* j) { (*j)["shard"]["index"] = 2; })),
              HasSubstr("shard.json: /shard: expected 0 <= index < count"));
  // Well formed, but not the shard's samples: a row dropped, a row moved to another index.
  EXPECT_THAT(MergeError({p0, edited("dropped.json", [](nlohmann::json* j) { (*j)["results"].erase(9); })}, s.gains),
              HasSubstr("dropped.json: /results: 9 samples, shard 1/2 of 21 runs has 10"));
  EXPECT_THAT(MergeError({p0, edited("moved.json", [](nlohmann::json* j) { (*j)["results"][1][0] = 4; })}, s.gains),
              HasSubstr("moved.json: /results/1/0: sample 4, expected 3"));
  EXPECT_THAT(MergeError({p0, edited("tool.json", [](nlohmann::json* j) { (*j)["tool"] = "pneumo validate 0.0.1"; })},
                         s.gains),
              HasSubstr("tool.json: /tool: written by pneumo validate 0.0.1"));
}

// P ranks as threads of this process: AllGather is a barrier that hands every rank every share.
class ThreadRanks {
 public:
  explicit ThreadRanks(int size) : size_(size), slots_(static_cast<std::size_t>(size)) {}
  int size() const { return size_; }
  std::vector<std::string> Exchange(int rank, const std::string& mine) {
    std::unique_lock lock(mutex_);
    const std::size_t generation = generation_;
    slots_[static_cast<std::size_t>(rank)] = mine;
    if (++arrived_ == size_) {
      gathered_ = slots_, arrived_ = 0, ++generation_;
      cv_.notify_all();
    } else {
      cv_.wait(lock, [&] { return generation_ != generation; });
    }
    return gathered_;  // a rank cannot start the next exchange before every rank left this one
  }

 private:
  int size_, arrived_{0};
  std::size_t generation_{0};
  std::vector<std::string> slots_, gathered_;
  std::mutex mutex_;
  std::condition_variable cv_;
};

class ThreadRank final : public Distribution {
 public:
  ThreadRank(ThreadRanks* group, int rank) : group_(group), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return group_->size(); }
  std::vector<std::string> AllGather(const std::string& mine) const override { return group_->Exchange(rank_, mine); }

 private:
  ThreadRanks* group_;
  int rank_;
};

// Runs body(rank) on `size` in-process ranks at once and joins them.
template <typename Body>
void OnRanks(int size, const Body& body) {
  ThreadRanks group(size);
  std::vector<std::thread> ranks;
  for (int r = 0; r < size; ++r)
    ranks.emplace_back([&, r] {
      const ThreadRank rank(&group, r);
      body(rank);
    });
  for (std::thread& t : ranks) t.join();
}

TEST(Distribution, ThreeRanksGiveEveryRankTheValidationOfOneProcess) {
  const Scenario s = ShortScenario();
  const Spec spec = DefaultSpec();
  ValidationOptions o;
  o.sampling = Sampling();
  o.threads = 3;
  o.keep_traces_below = 8;
  const ValidationResult one = Validate(s, spec, o);
  std::vector<std::optional<ValidationResult>> by_rank(3);
  OnRanks(3, [&](const Distribution& rank) {
    ValidationOptions mine = o;
    mine.threads = 1;
    mine.distribution = &rank;
    by_rank[static_cast<std::size_t>(rank.rank())] = Validate(s, spec, mine);
  });
  for (std::size_t r = 0; r < 3; ++r) {
    ASSERT_TRUE(by_rank[r]);
    EXPECT_EQ(ValidationBlock(*by_rank[r], spec, "b").dump(), ValidationBlock(one, spec, "b").dump()) << r;
    ASSERT_EQ(by_rank[r]->monte_carlo.traces.size(), 8u);
    for (std::size_t i = 0; i < 8; ++i) {
      EXPECT_EQ(by_rank[r]->monte_carlo.traces[i].error_m, one.monte_carlo.traces[i].error_m) << r << " " << i;
      EXPECT_EQ(by_rank[r]->monte_carlo.traces[i].u_V, one.monte_carlo.traces[i].u_V) << r << " " << i;
    }
  }
}

TEST(Distribution, TasksRunOnTheirRankAndEveryRankGetsEveryResult) {
  constexpr std::size_t kTasks = 7;
  std::vector<std::vector<std::size_t>> ran(3);
  std::vector<std::vector<std::string>> got(3);
  OnRanks(3, [&](const Distribution& d) {
    const auto r = static_cast<std::size_t>(d.rank());
    std::mutex m;
    got[r] = detail::RunTasks(kTasks, 2, &d, [&](std::size_t j) {
      const std::lock_guard lock(m);
      ran[r].push_back(j);
      return "task " + std::to_string(j);
    });
  });
  for (std::size_t r = 0; r < 3; ++r) {
    std::sort(ran[r].begin(), ran[r].end());
    std::vector<std::size_t> expected;
    for (std::size_t j = r; j < kTasks; j += 3) expected.push_back(j);
    EXPECT_EQ(ran[r], expected) << "rank " << r << " runs the positions j = r mod 3, once each";
    ASSERT_EQ(got[r].size(), kTasks);
    for (std::size_t j = 0; j < kTasks; ++j) EXPECT_EQ(got[r][j], "task " + std::to_string(j));
  }
}

TEST(Distribution, ATaskThatThrowsThrowsOnEveryRankWithTheLowestPositionsMessage) {
  std::vector<std::string> what(3);
  OnRanks(3, [&](const Distribution& d) {
    try {
      detail::RunTasks(6, 1, &d, [](std::size_t j) -> std::string {
        if (j == 4 || j == 5) throw std::invalid_argument("task " + std::to_string(j) + " failed");
        return "fine";
      });
    } catch (const std::exception& e) {
      what[static_cast<std::size_t>(d.rank())] = e.what();
    }
  });
  EXPECT_EQ(what[1], "task 4 failed");  // its own exception
  EXPECT_EQ(what[0], "task 4 failed (on process 1)");
  EXPECT_EQ(what[2], "task 4 failed (on process 1)");  // not its own task 5: the lowest position
  EXPECT_THROW(detail::RunTasks(6, 3, nullptr, [](std::size_t j) -> std::string {
                 if (j == 2) throw std::invalid_argument("two");
                 return "";
               }),
               std::invalid_argument);
}

TEST(Distribution, TheWorstCaseSearchIsTheSameOnAnyThreadsAndRanks) {
  const Scenario s = ShortScenario();
  const Spec spec = DefaultSpec();
  ValidationOptions o;
  o.sampling = Sampling();
  o.threads = 1;
  o.falsify_budget = 82;  // 4 chains of 21, 21, 20, 20 simulations: CRS2 (12 or 13) then SBPLX
  const ValidationResult one = Validate(s, spec, o);
  ASSERT_TRUE(one.worst_case);
  EXPECT_EQ(one.worst_case->start_indices.size(), 4u);
  EXPECT_LE(one.worst_case->simulations, 82u);
  EXPECT_GE(one.worst_case->score, one.worst_case->start_score);
  // The block less the thread count it records.
  const auto block = [&](const ValidationResult& r) {
    nlohmann::json b = ValidationBlock(r, spec, "b");
    b.erase("threads");
    return b.dump();
  };
  const std::string expected = block(one);
  for (int threads : {2, 4}) {
    ValidationOptions t = o;
    t.threads = threads;
    EXPECT_EQ(block(Validate(s, spec, t)), expected) << threads << " threads";
  }
  std::vector<std::string> by_rank(3);
  OnRanks(3, [&](const Distribution& d) {
    ValidationOptions mine = o;
    mine.threads = 2;
    mine.distribution = &d;
    by_rank[static_cast<std::size_t>(d.rank())] = block(Validate(s, spec, mine));
  });
  for (std::size_t r = 0; r < 3; ++r) EXPECT_EQ(by_rank[r], expected) << "rank " << r;
}

}  // namespace
}  // namespace pneumo::validate
