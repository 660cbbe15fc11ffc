#include <sstream>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/monitor/cusum.hpp"

namespace repmon::experiments {

int RunCusumCommand(const CusumCommandArgs& args) {
  CheckOutputFiles(args.output, args.summary, {args.input});
  if (args.drift.has_value() == args.nominal.has_value()) {
    throw InputError("cusum: give either --drift NU or --nominal N (with --kappa K)");
  }
  const Eigen::VectorXd values = ReadValues(ReadInputCsv(args.input, {args.column}, args.delimiter),
                                            args.column, args.missing);
  monitor::CusumOptions options;
  options.threshold = args.threshold;
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why, ErrorPlace::Parameter("--threshold"));
  double drift = 0.0;
  try {
    drift = args.drift ? *args.drift
                       : monitor::DriftFromNominal(values, *args.nominal, args.kappa).Value();
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(args.input));
  }
  if (args.arl) {
    if (!args.nominal) throw InputError("needs --nominal N", ErrorPlace::Parameter("--arl"));
    try {
      options.threshold = monitor::DesignThreshold(
          values.head(std::min<Eigen::Index>(*args.nominal, values.size())), drift, *args.arl,
          args.arl_method);
    } catch (const InputError& e) {
      throw e.In(ErrorPlace::File(args.input));
    }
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
  if (args.nominal) {
    summary["nominal_increments"] = *args.nominal;
    summary["kappa"] = args.kappa;
  }
  AddThreshold(summary, options.threshold, args.arl, args.arl_method);
  summary["first_alarm"] = result.first_alarm ? nlohmann::ordered_json(*result.first_alarm)
                                              : nlohmann::ordered_json(nullptr);
  ReportRun(args.summary, summary,
            "cusum: drift " + FormatNumber(drift) +
                ThresholdNote(options.threshold, args.arl, args.arl_method));
  return 0;
}

}  // namespace repmon::experiments
