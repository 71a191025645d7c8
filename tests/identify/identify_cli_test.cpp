// `pneumo identify` as a user runs it: the written model reads back and carries its fit and
// provenance; a bad log is exit 2 naming the file and line; data without excitation is a
// non-zero exit with the reason and no model written.

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pneumo/identify/report.hpp"
#include "pneumo/model/json_io.hpp"
#include "support/run_command.hpp"
#include "support/test_dir.hpp"

namespace {

using ::testing::HasSubstr;

using pneumo::test::Output;
using pneumo::test::RunCommand;

const std::string kPneumo = PNEUMO_BINARY_DIR "/apps/pneumo";
const std::string kData = PNEUMO_SOURCE_DIR "/data";

std::filesystem::path TempDir() { return pneumo::test::FreshTestDir("pneumo_identify_cli"); }

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// formats.md: mass_kg is the mass the operator put on the carriage, identify's prior. A log
// without it gets the initial model's mass as its prior, and the output says so.
TEST(IdentifyCommand, SaysWhichLogGaveNoMassAndWhatPriorItGot) {
  const auto dir = TempDir();
  // A long path: the note is not cut short (it was, at 160 characters).
  const std::filesystem::path deep = dir / std::string(120, 'd');
  std::filesystem::create_directories(deep);
  const std::string log = (deep / "nomass.csv").string();
  {
    std::ifstream in(kData + "/logs/tracking_17kg.csv");
    std::ofstream out(log);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("# mass_kg:", 0) != 0) out << line << "\n";
  }
  const pneumo::model::Model initial = pneumo::model::ReadModel(kData + "/nominal_model.json");
  const Output r = RunCommand(kPneumo + " identify " + log + " --initial " + kData +
                              "/nominal_model.json --flow " + kData + "/flow_bench_P.csv " +
                              kData + "/flow_bench_N.csv -o " + (dir / "model.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  char expected[160];
  std::snprintf(expected, sizeof expected, "its mass prior is the initial model's %g kg",
                initial.mechanics.mass_kg);
  EXPECT_THAT(r.out, HasSubstr("mass prior: " + log + " gives no mass_kg: "));
  EXPECT_THAT(r.out, HasSubstr(expected));
  const pneumo::model::Model m = pneumo::model::ReadModel((dir / "model.json").string());
  EXPECT_THAT(m.fit.at("mass_prior_note").get<std::string>(), HasSubstr(expected));
  ASSERT_EQ(m.fit.at("logs").size(), 1u);
  EXPECT_EQ(m.fit.at("logs")[0].at("mass_prior_kg").get<double>(), initial.mechanics.mass_kg)
      << "the prior the fit used, not the fitted model's mass";
}

TEST(IdentifyCommand, WritesAModelThatReadsBackWithFitAndProvenance) {
  const auto dir = TempDir();
  const std::string log = kData + "/logs/tracking_17kg.csv";
  const Output r = RunCommand(kPneumo + " identify " + log + " --initial " + kData +
                              "/nominal_model.json --flow " + kData + "/flow_bench_P.csv " +
                              kData + "/flow_bench_N.csv --box-out " + (dir / "box.json").string() +
                              " -o " + (dir / "model.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("status: converged"));
  EXPECT_THAT(r.out, HasSubstr("wrote " + (dir / "model.json").string()));

  const pneumo::model::Model m = pneumo::model::ReadModel((dir / "model.json").string());
  EXPECT_EQ(m.fit.at("status"), "converged");
  EXPECT_GE(m.fit.at("flow_degree").get<int>(), 1);
  ASSERT_EQ(m.fit.at("logs").size(), 1u);
  EXPECT_GT(m.fit.at("logs")[0].at("p_P_fit_percent").get<double>(), 50.0);
  EXPECT_TRUE(m.fit.at("parameters").contains("polytropic_k"));
  EXPECT_EQ(m.provenance.at("tool"), "pneumo identify");
  bool log_hash = false, initial_listed = false;
  for (const auto& input : m.provenance.at("inputs")) {
    if (input.at("name") == log) {
      log_hash = true;
      EXPECT_EQ(input.at("sha256"), pneumo::identify::Sha256OfFile(log));
    }
    initial_listed |= input.at("role") == "initial";
  }
  EXPECT_TRUE(log_hash) << m.provenance.dump();
  EXPECT_TRUE(initial_listed) << m.provenance.dump();
  EXPECT_TRUE(m.provenance.at("options").contains("segment_length_s"));
  const pneumo::model::UncertaintyBox box = pneumo::model::ReadBox((dir / "box.json").string());
  EXPECT_GT(box.mass_rel, 0.0);
  // What the data cannot tell, against the paper's trajectory by default.
  EXPECT_THAT(r.out, HasSubstr("coverage of the (u, p) plane against the operating trajectory"));
  ASSERT_TRUE(m.fit.contains("coverage")) << m.fit.dump();
  EXPECT_THAT(m.fit.at("coverage").at("operating").get<std::string>(), HasSubstr("the paper's trajectory"));
  EXPECT_FALSE(m.fit.at("coverage").at("regions").empty());
}

// --trajectory is the coverage's operating trajectory; --no-coverage leaves the step out.
// One log and no flow bench: the 17 kg log never reaches 7 bar in chamber P, and the fit's
// psi_pos there comes out negative (formats.md forbids it). The model would be refused by every
// reader, so identify says why and writes nothing, rather than a file nothing can load.
TEST(IdentifyCommand, AModelItsReaderWouldRefuseIsNotWritten) {
  const auto dir = TempDir();
  const Output r = RunCommand(kPneumo + " identify " + kData + "/logs/tracking_17kg.csv --initial " +
                              kData + "/nominal_model.json -o " + (dir / "model.json").string() +
                              " 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("breaks a rule of pneumo.model/1 where the data do not reach"));
  EXPECT_THAT(r.out, HasSubstr("psi must be positive"));
  EXPECT_FALSE(std::filesystem::exists(dir / "model.json"));
}

// --dead-volumes auto: one log and no bench, with the lag given, the fit with the volumes free
// trades them against chamber N's psi_neg where no data reach (negative at 1 bar). That model
// determines nothing, so auto keeps the initial volumes and says why.
TEST(IdentifyCommand, AutoVolumesFallBackWhenTheFreeFitBreaksTheModelRules) {
  const auto dir = TempDir();
  const std::string common = kPneumo + " identify " + kData + "/logs/tracking_17kg.csv --initial " +
                             kData + "/nominal_model.json --valve-lag-ms 2";
  const Output free = RunCommand(common + " --dead-volumes free -o " + (dir / "free.json").string() + " 2>&1");
  EXPECT_EQ(free.exit_code, 1) << free.out;
  EXPECT_THAT(free.out, HasSubstr("psi must be positive"));
  const Output r = RunCommand(common + " --dead-volumes auto -o " + (dir / "auto.json").string() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const pneumo::model::Model m = pneumo::model::ReadModel((dir / "auto.json").string());
  const pneumo::model::Model initial = pneumo::model::ReadModel(kData + "/nominal_model.json");
  EXPECT_FALSE(m.fit.at("dead_volumes").at("estimated").get<bool>());
  EXPECT_THAT(m.fit.at("dead_volumes").at("note").get<std::string>(),
              HasSubstr("the fit with them free (sd "));
  EXPECT_THAT(m.fit.at("dead_volumes").at("note").get<std::string>(),
              HasSubstr("breaks a rule of pneumo.model/1 where the data do not reach (the fitted "
                        "model: /flow/N/psi_neg_kg_per_s_V: psi must be positive"));
  EXPECT_EQ(m.geometry.dead_volume_P_m3, initial.geometry.dead_volume_P_m3);
  EXPECT_EQ(m.geometry.dead_volume_N_m3, initial.geometry.dead_volume_N_m3);
}

TEST(IdentifyCommand, CoverageFollowsTrajectoryAndNoCoverageLeavesItOut) {
  const auto dir = TempDir();
  const std::string common = kPneumo + " identify " + kData + "/logs/tracking_17kg.csv --initial " +
                             kData + "/nominal_model.json --flow " + kData + "/flow_bench_P.csv " +
                             kData + "/flow_bench_N.csv --json -o " + (dir / "model.json").string();
  const Output gentle = RunCommand(common + " --trajectory " + kData + "/trajectory_gentle.json 2>/dev/null");
  ASSERT_EQ(gentle.exit_code, 0) << gentle.out;
  const nlohmann::json g = nlohmann::json::parse(gentle.out);
  EXPECT_THAT(g.at("fit").at("coverage").at("operating").get<std::string>(),
              HasSubstr("trajectory_gentle.json"));
  const Output off = RunCommand(common + " --no-coverage 2>/dev/null");
  ASSERT_EQ(off.exit_code, 0) << off.out;
  EXPECT_FALSE(nlohmann::json::parse(off.out).at("fit").contains("coverage"));
}

// --json prints one object (nothing else on stdout) and --plot DIR writes the figures, each as
// PNG and SVG: measured vs model pressures and residuals per fitted and per held-out log, the
// flow characteristic of each chamber; the logs' names in the titles are plain text.
TEST(IdentifyCommand, JsonIsOneObjectAndPlotWritesTheFigures) {
  const auto dir = TempDir();
  const std::string plots = (dir / "plots").string();
  // The subshell keeps stderr (progress) out of what is parsed.
  const Output r = RunCommand("(" + kPneumo + " identify " + kData + "/logs/tracking_17kg.csv --initial " +
                              kData + "/nominal_model.json --flow " + kData + "/flow_bench_P.csv " +
                              kData + "/flow_bench_N.csv --validate-on " + kData +
                              "/logs/tracking_47kg_validation.csv --json --plot " + plots + " -o " +
                              (dir / "model.json").string() + " 2>/dev/null)");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws unless stdout is one object
  EXPECT_EQ(j.at("status"), "converged");
  EXPECT_EQ(j.at("fit").at("logs").size(), 1u);
  EXPECT_TRUE(j.at("box").contains("psi_rel"));
  std::vector<std::string> names;
  for (const auto& file : j.at("plots")) {
    const std::filesystem::path path = file.get<std::string>();
    EXPECT_GT(std::filesystem::file_size(path), 5000u) << path;
    if (path.extension() == ".svg") {
      EXPECT_THAT(ReadText(path), HasSubstr("<svg")) << path;
    }
    names.push_back(path.filename().string());
  }
  std::vector<std::string> expected;
  for (const char* figure : {"log1_pressures", "log1_residuals", "heldout1_pressures", "heldout1_residuals",
                             "flow_P", "flow_N"})
    for (const char* ext : {".png", ".svg"}) expected.push_back(figure + std::string(ext));
  EXPECT_THAT(names, ::testing::UnorderedElementsAreArray(expected));
  // gnuplot's enhanced text would make "k" of tracking_17kg a subscript: titles naming a log are
  // noenhanced, in both renderings; the held-out log is named as such.
  for (const auto& [script, log] : {std::pair{"log1_pressures.gp", "tracking_17kg.csv"},
                                    {"log1_residuals.gp", "tracking_17kg.csv"},
                                    {"heldout1_pressures.gp", "tracking_47kg_validation.csv (held out)"}}) {
    std::istringstream in(ReadText(std::filesystem::path(plots) / script));
    int named = 0;
    for (std::string line; std::getline(in, line);)
      if (line.find(log) != std::string::npos) {
        ++named;
        EXPECT_THAT(line, HasSubstr("noenhanced")) << script;
      }
    EXPECT_EQ(named, 2) << script;
  }
}

TEST(IdentifyCommand, BadLogExitsTwoNamingFileAndLine) {
  const auto dir = TempDir();
  // The 17 kg log with a non-number in the u column of its third data row.
  std::istringstream in(ReadText(kData + "/logs/tracking_17kg.csv"));
  std::ofstream out(dir / "bad.csv");
  std::string line;
  int line_number = 0, data_rows = 0, bad_line = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line[0] != '#' && line[0] != 't' && ++data_rows == 3) {
      const auto comma = line.find(',');
      line = line.substr(0, comma) + ",oops" + line.substr(line.find(',', comma + 1));
      bad_line = line_number;
    }
    out << line << "\n";
  }
  out.close();
  ASSERT_GT(bad_line, 0);
  const std::string bad = (dir / "bad.csv").string();
  const Output r = RunCommand(kPneumo + " identify " + bad + " --initial " + kData +
                              "/nominal_model.json -o " + (dir / "model.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  // file:line: column, what was expected
  EXPECT_THAT(r.out, HasSubstr(bad + ":" + std::to_string(bad_line) + ": column 'u'"));
  EXPECT_THAT(r.out, HasSubstr("found 'oops'"));
  EXPECT_FALSE(std::filesystem::exists(dir / "model.json"));
}

TEST(IdentifyCommand, LogWithoutExcitationExitsNonZeroWithTheReasonAndWritesNoModel) {
  const auto dir = TempDir();
  std::ofstream out(dir / "still.csv");
  out << "# pneumo.log/1\n# mass_kg: 27\n# supply_pressure_Pa: 700000\n# sample_time_s: 0.004\n"
      << "t[s],u[V],p_P[Pa],p_N[Pa],y[m]\n";
  for (int i = 0; i < 400; ++i)
    out << 0.004 * i << ",0," << 4.0e5 << "," << 4.2e5 << ",0.01\n";
  out.close();
  const Output r = RunCommand(kPneumo + " identify " + (dir / "still.csv").string() +
                              " --initial " + kData + "/nominal_model.json -o " +
                              (dir / "model.json").string());
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("insufficient_excitation"));
  EXPECT_THAT(r.out, HasSubstr("still.csv': no excitation: u is constant"));
  EXPECT_FALSE(std::filesystem::exists(dir / "model.json"));
}

}  // namespace

namespace {

// --valve-lag-ms: a given lag is recorded in the model (fit.valve_lag) and said; a value that is
// neither a number of ms in [0, 100] nor auto is exit 2 naming the option, before anything is
// written, in identify and in the pipeline.
// --phi-bound absolute: the box's leakage bound in kg/s (formats.md phi_abs_kg_per_s) with
// phi_rel 0, recorded in the provenance; relative (the default) writes no absolute part; any
// other value is exit 2 before anything is written.
TEST(IdentifyCommand, PhiBoundAbsoluteWritesTheAbsoluteLeakageBound) {
  const auto dir = TempDir();
  const std::string args = kData + "/logs/tracking_17kg.csv --initial " + kData +
                           "/nominal_model.json --flow " + kData + "/flow_bench_P.csv " + kData +
                           "/flow_bench_N.csv";
  for (const std::string bound : {"absolute", "relative"}) {
    const Output r = RunCommand(kPneumo + " identify " + args + " --phi-bound " + bound + " --box-out " +
                                (dir / (bound + "_box.json")).string() + " -o " +
                                (dir / (bound + ".json")).string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const pneumo::model::UncertaintyBox box = pneumo::model::ReadBox((dir / (bound + "_box.json")).string());
    const pneumo::model::Model m = pneumo::model::ReadModel((dir / (bound + ".json")).string());
    EXPECT_EQ(m.provenance.at("options").at("phi_bound"), bound);
    if (bound == "absolute") {
      EXPECT_EQ(box.phi_rel, 0.0);
      // Both valves benched: the fit's leakage error at the bench points, below the leakage
      // itself (1.5 % of C_max: 0.11 g/s at the pressure ends on the bench files), and not 0.
      EXPECT_GT(box.phi_abs_kg_per_s, 0.0);
      EXPECT_LT(box.phi_abs_kg_per_s, 1e-4);
      EXPECT_THAT(r.out, HasSubstr(" phi 0.000 psi "));
      EXPECT_THAT(r.out, ::testing::Not(HasSubstr("phi 0 g/s (absolute)")));
    } else {
      EXPECT_GT(box.phi_rel, 0.0);
      EXPECT_EQ(box.phi_abs_kg_per_s, 0.0);
      EXPECT_THAT(r.out, HasSubstr("phi 0 g/s (absolute)"));
    }
  }
  const Output b = RunCommand(kPneumo + " identify " + args + " --phi-bound peak -o " +
                              (dir / "bad.json").string());
  EXPECT_EQ(b.exit_code, 2) << b.out;
  EXPECT_THAT(b.out, HasSubstr("--phi-bound"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.json"));
}

TEST(IdentifyCommand, ValveLagIsRecordedAndABadOneIsRefusedBeforeWriting) {
  const auto dir = TempDir();
  const std::string log = kData + "/logs/tracking_17kg.csv";
  const std::string initial = " --initial " + kData + "/nominal_model.json";
  const Output r = RunCommand(kPneumo + " identify " + log + initial + " --valve-lag-ms 2 -o " +
                              (dir / "model.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("valve lag: 2 ms (--valve-lag-ms)"));
  const pneumo::model::Model m = pneumo::model::ReadModel((dir / "model.json").string());
  EXPECT_EQ(m.fit.at("valve_lag").at("lag_s").get<double>(), 0.002);
  EXPECT_FALSE(m.fit.at("valve_lag").at("estimated").get<bool>());
  EXPECT_EQ(m.provenance.at("options").at("valve_lag_s").get<double>(), 0.002);
  EXPECT_FALSE(m.provenance.at("options").at("estimate_valve_lag").get<bool>());

  // fit: the lag fitted with the model (the sample rig's spools lag 2 ms), with its sd.
  const Output f = RunCommand(kPneumo + " identify " + log + initial + " --valve-lag-ms fit -o " +
                              (dir / "fitted.json").string());
  ASSERT_EQ(f.exit_code, 0) << f.out;
  EXPECT_THAT(f.out, HasSubstr("fitted with the model (sd "));
  const pneumo::model::Model fm = pneumo::model::ReadModel((dir / "fitted.json").string());
  EXPECT_TRUE(fm.fit.at("valve_lag").at("estimated").get<bool>());
  EXPECT_NEAR(fm.fit.at("valve_lag").at("lag_s").get<double>(), 0.002, 0.5e-3);
  EXPECT_TRUE(fm.provenance.at("options").at("estimate_valve_lag").get<bool>());
  EXPECT_EQ(fm.provenance.at("options").at("valve_lag_estimate"), "joint");

  for (const std::string bad : {"2x", "-1", "101", "nan"}) {
    const Output b = RunCommand(kPneumo + " identify " + log + initial + " --valve-lag-ms " + bad +
                                " -o " + (dir / "bad_model.json").string());
    EXPECT_EQ(b.exit_code, 2) << bad << "\n" << b.out;
    EXPECT_THAT(b.out, HasSubstr("--valve-lag-ms")) << bad;
    EXPECT_THAT(b.out, HasSubstr("'" + bad + "' is neither a lag in [0, 100] ms nor auto")) << bad;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad_model.json")) << bad;
  }
  // auto on the 17 kg log of the virtual rig, whose spool lag is 2 ms (data/rig_default.json):
  // the estimate within 1 ms of it, every candidate scored, and provenance saying it was asked.
  const Output a = RunCommand(kPneumo + " identify " + log + initial + " --flow " + kData +
                              "/flow_bench_P.csv " + kData + "/flow_bench_N.csv" +
                              " --valve-lag-ms auto -o " + (dir / "auto.json").string());
  ASSERT_EQ(a.exit_code, 0) << a.out;
  EXPECT_THAT(a.out, HasSubstr("ms, estimated (the logs' simulated-pressure fit by lag: 0 ms "));
  const pneumo::model::Model e = pneumo::model::ReadModel((dir / "auto.json").string());
  const auto& lag = e.fit.at("valve_lag");
  EXPECT_TRUE(lag.at("estimated").get<bool>());
  EXPECT_NEAR(lag.at("lag_s").get<double>(), 0.002, 0.001);
  EXPECT_FALSE(lag.at("at_range_end").get<bool>());
  EXPECT_THAT(a.out, ::testing::Not(HasSubstr("at the end of the candidates' range")));
  EXPECT_GE(lag.at("scores").size(), 8u);  // 0..6 ms, then the best one's neighbours
  EXPECT_TRUE(e.provenance.at("options").at("estimate_valve_lag").get<bool>());
  EXPECT_EQ(e.provenance.at("options").at("valve_lag_s").get<double>(),
            lag.at("lag_s").get<double>());

  const Output p = RunCommand(kPneumo + " pipeline " + log + initial + " --valve-lag-ms 2x -o " +
                              (dir / "pipeline").string());
  EXPECT_EQ(p.exit_code, 2) << p.out;
  EXPECT_THAT(p.out, HasSubstr("'2x' is neither a lag in [0, 100] ms nor auto"));
  EXPECT_FALSE(std::filesystem::exists(dir / "pipeline"));
}

}  // namespace
