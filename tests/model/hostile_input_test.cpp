// Hostile and absurd inputs refused at the readers, naming the file, the field (and the line for
// CSV) and the rule: values a file may spell but the model cannot mean (issue 11, "Parsers and
// arguments"), and the all-or-nothing writes and signal clean-up of atomic_file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "../support/paper_model.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/flow_io.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::model {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using json = nlohmann::json;
namespace fs = std::filesystem;

template <class... M>
auto Throws(M... parts) {
  return ThrowsMessage<FormatError>(AllOf(HasSubstr(parts)...));
}

json PaperModelJson() { return ToJson(test::PaperModel()); }

Model FromJson(const json& j) { return ModelFromJson(j, "m.json"); }

// ---- pneumo.model/1 -------------------------------------------------------------------------

TEST(HostileModel, ThePaperModelOfPhysicsMdIsAccepted) {
  // Its psi_neg dips below zero at 1 bar by 0.8 % of its peak (a fit of a psi that vanishes).
  EXPECT_NO_THROW(FromJson(PaperModelJson()));
}

TEST(HostileModel, NegativePsiIsRefusedNamingTheField) {
  json j = PaperModelJson();
  j["flow"]["N"]["psi_pos_kg_per_s_V"] = {-8e-4, 0.0};
  EXPECT_THAT([&] { FromJson(j); },
              Throws("m.json: /flow/N/psi_pos_kg_per_s_V", "psi must be positive", "at 1 bar"));
}

TEST(HostileModel, PsiThatIsNegativeOverPartOfTheRangeIsRefused) {
  json j = PaperModelJson();
  // Positive at 1 bar, negative above 4 bar: 1e-3 - 2.5e-4 p.
  j["flow"]["P"]["psi_neg_kg_per_s_V"] = {1e-3, -2.5e-4};
  EXPECT_THAT([&] { FromJson(j); }, Throws("/flow/P/psi_neg_kg_per_s_V", "at 7 bar"));
}

TEST(HostileModel, APolynomialOfAThousandCoefficientsIsRefused) {
  json j = PaperModelJson();
  j["flow"]["P"]["phi_kg_per_s"] = std::vector<double>(1000, 0.0);
  EXPECT_THAT([&] { FromJson(j); },
              Throws("/flow/P/phi_kg_per_s", "at most 11 numbers, found 1000", "degree 10"));
}

TEST(HostileModel, AnAbsurdFlowIsRefused) {
  json j = PaperModelJson();
  j["flow"]["N"]["phi_kg_per_s"] = {2.0};  // 2 kg/s of leakage
  EXPECT_THAT([&] { FromJson(j); }, Throws("/flow/N/phi_kg_per_s", "reaches 2 kg/s"));
  j = PaperModelJson();
  j["flow"]["N"]["phi_kg_per_s"] = {0.0, 0.0, 1e300};  // overflows on the grid
  EXPECT_THAT([&] { FromJson(j); }, Throws("/flow/N/phi_kg_per_s"));
}

TEST(HostileModel, AbsurdPhysicalQuantitiesAreRefused) {
  const auto refuses = [](const char* pointer, double value, const std::string& text) {
    json j = PaperModelJson();
    j[json::json_pointer(pointer)] = value;
    EXPECT_THAT([&] { FromJson(j); }, Throws(std::string("m.json: ") + pointer, text)) << pointer;
  };
  refuses("/mechanics/mass_kg", 1e300, "must be in [0, 10000]");
  refuses("/mechanics/viscous_N_s_per_m", 1e300, "must be in");
  refuses("/mechanics/dry_friction_N", 1e300, "must be in");
  refuses("/mechanics/external_force_N", -1e300, "must be in");
  refuses("/geometry/stroke_m", 1e300, "must be in");
  refuses("/geometry/area_P_m2", 1e300, "must be in");
  refuses("/geometry/dead_volume_N_m3", 1e300, "at most 1 m^3");
  refuses("/gas/r_J_per_kg_K", 1e300, "must be in [100, 10000]");
  refuses("/gas/temperature_K", 1e300, "must be in");
  refuses("/supply_pressure_Pa", 1e308, "100 bar");
}

// ---- JSON numbers, box, gains, trajectory -------------------------------------------------------

class HostileFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pneumo_hostile_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& file, const std::string& text) const {
    const std::string path = (dir_ / file).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string PathOf(const std::string& file) const { return (dir_ / file).string(); }
  int TemporaryFiles() const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_))
      n += e.path().filename().string().find(".tmp.") != std::string::npos;
    return n;
  }
  fs::path dir_;
};

TEST_F(HostileFiles, ANumberBeyondADoubleIsAFormatErrorWithItsLine) {
  const std::string path = Write("overflow.json", "{\n  \"schema\": \"pneumo.box/1\",\n  \"viscous_rel\": 1e400\n}\n");
  EXPECT_THAT([&] { ReadBox(path); },
              Throws(path + ":3: the number 1e400 is out of the range of a double"));
}

TEST(HostileBox, AnAbsoluteLeakageBoundIsReadAndANegativeOrAbsurdOneRefused) {
  json j = ToJson(UncertaintyBox{});
  j.erase("phi_abs_kg_per_s");
  EXPECT_EQ(BoxFromJson(j, "b.json").phi_abs_kg_per_s, 0.0);  // optional, default 0
  j["phi_abs_kg_per_s"] = 1e-5;
  EXPECT_EQ(BoxFromJson(j, "b.json").phi_abs_kg_per_s, 1e-5);
  j["phi_abs_kg_per_s"] = -1e-5;
  EXPECT_THAT([&] { BoxFromJson(j, "b.json"); }, Throws("b.json: /phi_abs_kg_per_s", "must be in"));
  j["phi_abs_kg_per_s"] = 5.0;
  EXPECT_THAT([&] { BoxFromJson(j, "b.json"); }, Throws("b.json: /phi_abs_kg_per_s", "at most 1 kg/s"));
}

TEST(HostileBox, AnAbsurdFrictionRateIsRefused) {
  json j = ToJson(UncertaintyBox{});
  j["dry_friction_rate_N_per_s"] = 1e300;
  EXPECT_THAT([&] { BoxFromJson(j, "b.json"); }, Throws("/dry_friction_rate_N_per_s", "must be in"));
}

TEST(HostileGains, AbsurdGainsAreRefused) {
  Gains g;
  g.model = test::PaperModel();
  g.controller.alpha_m = 200, g.controller.alpha_M = 7000, g.controller.lambda_per_s = 15;
  EXPECT_NO_THROW(GainsFromJson(ToJson(g), "g.json"));
  json j = ToJson(g);
  j["controller"]["alpha_M"] = 1e300;
  EXPECT_THAT([&] { GainsFromJson(j, "g.json"); }, Throws("g.json: /controller/alpha_M", "must be in"));
  j = ToJson(g);
  j["controller"]["lambda_per_s"] = 1e300;
  EXPECT_THAT([&] { GainsFromJson(j, "g.json"); }, Throws("/controller/lambda_per_s"));
  j = ToJson(g);
  j["model"]["flow"]["P"]["psi_pos_kg_per_s_V"] = {-1e-3};
  EXPECT_THAT([&] { GainsFromJson(j, "g.json"); }, Throws("g.json: /model/flow/P/psi_pos_kg_per_s_V"));
}

json TrajectoryJson(const json& segments, double initial = -0.125) {
  return {{"schema", "pneumo.trajectory/1"}, {"initial_position_m", initial}, {"segments", segments}};
}

TEST(HostileTrajectory, DurationsThatWouldNeverEndAreRefused) {
  EXPECT_THAT([&] { TrajectoryFromJson(TrajectoryJson({{{"hold_s", 1e300}}}), "t.json"); },
              Throws("t.json: /segments/0/hold_s", "1 ms to an hour"));
  EXPECT_THAT([&] { TrajectoryFromJson(TrajectoryJson({{{"move_to_m", 0.1}, {"duration_s", 1e-9}}}), "t.json"); },
              Throws("/segments/0/duration_s"));
  json many = json::array();
  for (int i = 0; i < 5; ++i) many.push_back({{"hold_s", 1000.0}});
  EXPECT_THAT([&] { TrajectoryFromJson(TrajectoryJson(many), "t.json"); },
              Throws("t.json: /segments/3", "more than an hour"));
}

TEST(HostileTrajectory, PositionsOutsideAnyStrokeAreRefusedAtTheReader) {
  EXPECT_THAT([&] { TrajectoryFromJson(TrajectoryJson({{{"move_to_m", 1e300}, {"duration_s", 1.0}}}), "t.json"); },
              Throws("/segments/0/move_to_m"));
  EXPECT_THAT([&] { TrajectoryFromJson(TrajectoryJson({{{"hold_s", 1.0}}}, -7.0), "t.json"); },
              Throws("/initial_position_m"));
}

TEST(HostileTrajectory, CheckWithinStrokeNamesTheSegmentAndTheStroke) {
  const Trajectory t = TrajectoryFromJson(
      TrajectoryJson({{{"hold_s", 1.0}}, {{"move_to_m", 0.4}, {"duration_s", 1.0}}}), "t.json");
  EXPECT_THAT([&] { CheckWithinStroke(t, "t.json", 0.5, "the stroke of m.json"); },
              Throws("t.json: /segments/1/move_to_m: 0.4 m is outside the stroke of m.json, [-0.25, 0.25] m"));
  EXPECT_NO_THROW(CheckWithinStroke(t, "t.json", 1.0, "a 1 m stroke"));
  EXPECT_NO_THROW(CheckWithinStroke(PaperTrajectory(0.5), "paper", 0.5, "0.5 m"));
}

// ---- pneumo.log/1 and pneumo.flow/1 -------------------------------------------------------------

std::string Log(const std::string& rows, const std::string& metadata = "# mass_kg: 27\n",
                const std::string& header = "t[s],u[V],p_P[Pa],p_N[Pa],y[m]") {
  return "# pneumo.log/1\n" + metadata + header + "\n" + rows;
}

TEST(HostileLog, AbsurdPressureIsRefusedWithItsLine) {
  EXPECT_THAT([&] { ParseLog(Log("0,0,4e5,4e5,0\n0.004,0,1e308,4e5,0\n"), "l.csv"); },
              Throws("l.csv:5: column 'p_P'", "out of range", "100 bar"));
}

TEST(HostileLog, FiniteInTheFileButInfiniteAfterScalingIsRefused) {
  EXPECT_THAT([&] { ParseLog(Log("0,0,400,1e306,0\n", "", "t[s],u[V],p_P[kPa],p_N[kPa],y[m]"), "l.csv"); },
              Throws("l.csv:3: column 'p_N'", "'1e306' kPa, not finite in Pa"));
}

TEST(HostileLog, NegativeMassPriorIsRefusedWithItsLine) {
  EXPECT_THAT([&] { ParseLog(Log("0,0,4e5,4e5,0\n", "# rig: x\n# mass_kg: -27\n"), "l.csv"); },
              Throws("l.csv:3: metadata key 'mass_kg': must be in (0, 10000]"));
}

TEST(HostileLog, TimeRepeatedOrGoingBackIsRefused) {
  EXPECT_THAT([&] { ParseLog(Log("0,0,4e5,4e5,0\n0,0,4e5,4e5,0\n"), "l.csv"); },
              Throws("l.csv:5: column 't'", "must strictly increase"));
  EXPECT_THAT([&] { ParseLog(Log("1,0,4e5,4e5,0\n0.5,0,4e5,4e5,0\n"), "l.csv"); },
              Throws("l.csv:5: column 't'"));
}

TEST(HostileLog, ALogLongerThanADayIsRefused) {
  EXPECT_THAT([&] { ParseLog(Log("0,0,4e5,4e5,0\n1e9,0,4e5,4e5,0\n"), "l.csv"); },
              Throws("l.csv:5: column 't'", "more than a day"));
}

TEST(HostileLog, PositionsOutsideTheModelsStrokeNameTheLine) {
  const RigLog log = ParseLog(Log("0,0,4e5,4e5,0\n0.004,0,4e5,4e5,0.1\n0.008,0,4e5,4e5,5\n"), "l.csv");
  EXPECT_THAT([&] { CheckPositionsWithinStroke(log, "l.csv", 0.5, "m.json"); },
              Throws("l.csv:6: column 'y': 5 m is outside the stroke of m.json, [-0.25, 0.25] m"));
  EXPECT_NO_THROW(CheckPositionsWithinStroke(log, "l.csv", 10.0, "a long one"));
}

TEST(HostileLog, PressuresFarAboveTheSupplyNameTheLine) {
  const RigLog log = ParseLog(Log("0,0,4e5,4e5,0\n0.004,0,4e5,2e6,0\n"), "l.csv");
  EXPECT_THAT([&] { CheckPressuresWithinSupply(log, "l.csv", 7e5, "m.json"); },
              Throws("l.csv:5: column 'p_N': 2000000 Pa is above 1.5 x the supply pressure of m.json"));
  EXPECT_NO_THROW(CheckPressuresWithinSupply(log, "l.csv", 2e6, "m.json"));
}

TEST(HostileFlow, AbsurdFlowIsRefusedWithItsLine) {
  EXPECT_THAT([&] { ParseFlow("# pneumo.flow/1\nu[V],p[Pa],qm[kg/s]\n2,3e5,0.004\n2,3e5,10\n", "f.csv"); },
              Throws("f.csv:4: column 'qm'", "out of range"));
}

// ---- outputs: all or nothing, and no temporary file after a signal ------------------------------

TEST_F(HostileFiles, StagedWritesChangeNothingWhenOneOutputCannotBeWritten) {
  const std::string a = Write("a.json", "old a\n");
  StagedWrites w;
  w.Add(a, "new a\n");
  w.Add(PathOf("missing/b.json"), "new b\n");
  EXPECT_THROW(w.Commit(), std::runtime_error);
  EXPECT_EQ(ReadWholeFile(a), "old a\n");
  EXPECT_EQ(TemporaryFiles(), 0);
  StagedWrites ok;
  ok.Add(a, "new a\n");
  ok.Add(PathOf("b.json"), "new b\n");
  ok.Commit();
  EXPECT_EQ(ReadWholeFile(a), "new a\n");
  EXPECT_EQ(ReadWholeFile(PathOf("b.json")), "new b\n");
}

TEST_F(HostileFiles, CheckDirectoryWritableRefusesAFileAndAcceptsADirectoryToCreate) {
  const std::string file = Write("plots", "a file\n");
  EXPECT_THAT([&] { CheckDirectoryWritable(file); },
              ThrowsMessage<std::runtime_error>(HasSubstr("exists and is not a directory")));
  EXPECT_THAT([&] { CheckDirectoryWritable(file + "/sub"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("is not a directory")));
  EXPECT_NO_THROW(CheckDirectoryWritable(PathOf("new/deeper")));
  EXPECT_NO_THROW(CheckDirectoryWritable(dir_.string()));
}

// A real SIGTERM to a child process in the middle of an atomic write (held there by the test
// hook): the child dies of the signal, the target keeps its old contents, no *.tmp.* is left.
TEST_F(HostileFiles, ASignalDuringAWriteLeavesNoTemporaryFile) {
  const std::string target = Write("out.json", "old\n");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::setenv("PNEUMO_TEST_WRITE_PAUSE_MS", "20000", 1);
    RemoveTemporaryFilesOnSignals();
    WriteFileAtomically(target, "new\n");
    ::_exit(0);
  }
  // Wait for the temporary file to appear (the child holds it for 20 s).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (TemporaryFiles() == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(TemporaryFiles(), 1);
  ASSERT_EQ(::kill(child, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  EXPECT_EQ(TemporaryFiles(), 0);
  EXPECT_EQ(ReadWholeFile(target), "old\n");
}

}  // namespace
}  // namespace pneumo::model
