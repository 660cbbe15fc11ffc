#include <sstream>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/pipeline.hpp"

namespace repmon::experiments {

namespace {

// How many leading increments are nominal: --nominal counts executions (one more than the
// increments between them), --nominal-increments the increments themselves; empty with --drift.
std::optional<Eigen::Index> NominalIncrementCount(const CusumCommandArgs& args) {
  const int sources = int{args.drift.has_value()} + int{args.nominal.has_value()} +
                      int{args.nominal_increments.has_value()};
  if (sources != 1) {
    throw InputError(
        "cusum: give one of --drift NU, --nominal N (executions) or "
        "--nominal-increments M (with --kappa K)");
  }
  if (args.nominal) {
    if (*args.nominal < monitor::kMinNominalExecutions) {
      throw InputError("expected at least " + std::to_string(monitor::kMinNominalExecutions) +
                           " executions (their increments set the drift)",
                       ErrorPlace::Parameter("--nominal"));
    }
    return *args.nominal - 1;
  }
  if (args.nominal_increments) return *args.nominal_increments;
  return std::nullopt;
}

}  // namespace

int RunCusumCommand(const CusumCommandArgs& args) {
  CheckOutputFiles(args.output, args.summary, {args.input});
  const std::optional<Eigen::Index> nominal = NominalIncrementCount(args);
  if (args.arl && !nominal) {
    throw InputError("needs --nominal N or --nominal-increments M", ErrorPlace::Parameter("--arl"));
  }
  const Eigen::VectorXd values = ReadValues(ReadInputCsv(args.input, {args.column}, args.delimiter),
                                            args.column, args.missing);
  monitor::CusumOptions options;
  options.threshold = args.threshold;
  options.reset_after_alarm = args.reset_after_alarm;
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why, ErrorPlace::Parameter("--threshold"));
  double drift = 0.0;
  try {
    drift = nominal ? monitor::DriftFromNominal(values, *nominal, args.kappa).Value() : *args.drift;
    if (args.arl) {
      options.threshold =
          monitor::DesignThreshold(values.head(*nominal), drift, *args.arl, args.arl_method);
    }
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(args.input));
  }
  const monitor::CusumResult result = monitor::RunCusum(values, drift, options);
  std::ostringstream out;
  out << "index,value,statistic,alarm\n";
  for (Eigen::Index j = 0; j < values.size(); ++j) {
    out << j << ',' << FormatNumber(values(j)) << ',' << FormatNumber(result.statistic(j)) << ','
        << (result.alarm(j) ? 1 : 0) << '\n';
  }
  WriteTextAtomically(args.output, out.str());
  nlohmann::ordered_json summary;
  summary["command"] = "cusum";
  summary["input"] = args.input;
  summary["increments"] = values.size();
  summary["drift"] = drift;
  if (nominal) {
    summary["nominal_increments"] = *nominal;
    summary["kappa"] = args.kappa;
  }
  AddThreshold(summary, options.threshold, args.arl, args.arl_method);
  summary["reset_after_alarm"] = args.reset_after_alarm;
  summary["first_alarm"] = result.first_alarm ? nlohmann::ordered_json(*result.first_alarm)
                                              : nlohmann::ordered_json(nullptr);
  ReportRun(args.summary, summary,
            "cusum: drift " + FormatNumber(drift) +
                ThresholdNote(options.threshold, args.arl, args.arl_method));
  return 0;
}

}  // namespace repmon::experiments
