// The stage commands as functions, so that `pneumo pipeline` and the Python module (python/src)
// run exactly what the individual commands run: each takes its parsed arguments, prints what the
// command prints (with json, its one JSON document on std::cout) and returns the exit code.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pneumo/identify/identify.hpp"
#include "pneumo/tune/tune.hpp"
#include "pneumo/validate/junit.hpp"

namespace pneumo::apps {

// pneumo identify: exit 0 when the fit converged and the model was written, 1 when it did not.
struct IdentifyArgs {
  std::vector<std::string> logs;
  std::string initial_path;
  std::vector<std::string> flows;
  std::vector<std::string> validate_on;
  bool free_dead_volumes{false};  // shorthand for dead_volumes "free"
  std::string dead_volumes{"fixed"};
  std::string phi_bound{"relative"};  // --phi-bound: the box's leakage bound, relative or absolute
  double valve_prior_rel{identify::IdentifyOptions{}.valve_prior_rel};  // --valve-prior
  std::string valve_lag_ms{"0"};  // --valve-lag-ms: a number of ms, or "auto"
  bool autodiff{false};
  std::string box_out;
  std::string plot_dir;
  bool json{false};
  std::string output;
  int flow_degree{0};
  double segment_length_s{0.15};
  int threads{2};
  // Coverage: the operating trajectory (default the paper's), the gains whose law tracks it
  // (default the hand-tuned settings), or none at all.
  std::string trajectory_path;
  std::string operating_gains_path;
  bool no_coverage{false};
};

int RunIdentify(const IdentifyArgs& args);
// --valve-lag-ms: a lag in [0, 100] ms, or "auto" (estimated); throws CLI::ValidationError.
void SetValveLag(const std::string& text, identify::IdentifyOptions* options);

// pneumo synthesize: exit 0 when certified gains were written (for the full box or the largest
// fraction of it that has gains), 1 when none exist.
struct SynthesizeArgs {
  std::string model_path, box_path, trajectory_path, output_path;
  std::string domain{"tube"}, solver{"nlopt"}, objective{"accuracy"};
  double u_max_V{10.0}, sample_time_s{0.004}, margin{0.10}, gap{0.05};
  double pressure_margin_Pa{0.3e5};
  int threads{2};
  bool json{false};
  bool progress{true};  // the branch and bound's progress lines on stderr
};

int RunSynthesize(const SynthesizeArgs& args);

// pneumo check-gains: exit 0 when eq. 18 and |u| <= u_max hold and the file's blocks still bind
// its gains, 1 when not.
struct CheckGainsArgs {
  std::string gains_path, box_path;
  std::string domain{"tube"};  // for a file without a certificate
  bool json{false};
  int threads{2};
};

int RunCheckGains(const CheckGainsArgs& args);

// pneumo validate: exit 0 pass, 1 fail.
struct ValidateArgs {
  std::string gains_path;
  std::string plant{"model"};
  std::string box_path;
  std::string spec_path;
  std::size_t runs{1000};
  std::uint64_t seed{1};
  int threads{0};
  std::string sampling{"lhs"};
  std::string report_dir;
  std::string junit_path;
  std::optional<std::size_t> replay;
  std::size_t falsify{0};
  std::string trajectory_path;
  std::string rig_path;
  bool no_write{false};
  bool json{false};
  std::string command_line;
  // When set, the validation's JUnit suite is stored here (the pipeline's junit.xml holds it).
  validate::JUnitSuite* junit_suite{nullptr};
  // Which flags were given (replay takes the others from the validation block).
  bool given_plant{}, given_runs{}, given_seed{}, given_sampling{};
  // Shards (validate_shards.hpp): --shard K/N -o PART.json runs one shard; --merge PART.json ...
  // combines the parts into the validation one process would write.
  std::string shard;
  std::string part_output;
  std::vector<std::string> merge;
};

int RunValidate(const ValidateArgs& args);
// The command as a user would type it again (the flags that matter): the report records it.
std::string ValidateCommandLine(const ValidateArgs& args);

// pneumo tune: exit 0 when the tuned gains pass validation over the whole box (and the
// envelope), 1 when they do not (the gains file is written either way).
struct TuneArgs {
  std::string model_path, box_path, trajectory_path, spec_path, start_path, rig_path, output_path;
  std::string plant{"model"}, domain{"tube"}, mass_range;
  std::size_t budget{60000};
  std::size_t noise_draws{1};         // sensor seeds per plant of the scenario set
  std::size_t noise_joins{tune::TuneOptions{}.noise_joins};  // breaking noise draws that join, per round
  std::size_t runs{1000};             // random runs of the final validation
  std::uint64_t seed{1};
  int threads{0};
  double sample_time_s{0.004}, u_max_V{10.0};
  bool json{false};
  std::string command_line;
};

int RunTune(const TuneArgs& args);
// The command as a user would type it again, every flag that changes the result: the gains
// file's tuning block records it.
std::string TuneCommandLine(const TuneArgs& args);

}  // namespace pneumo::apps
