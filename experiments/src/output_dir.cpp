#include "repmon/experiments/output_dir.hpp"

#include <unistd.h>

#include <system_error>

#include "repmon/error.hpp"

namespace repmon::experiments {

StagedOutputDir::StagedOutputDir(std::filesystem::path destination)
    : destination_(std::move(destination)) {
  if (destination_.empty())
    throw InputError("an output folder is required", ErrorPlace::Parameter("--out"));
  if (std::filesystem::exists(destination_)) {
    throw InputError(destination_.string() + ": exists already; remove it or choose another --out");
  }
  const auto parent =
      destination_.has_parent_path() ? destination_.parent_path() : std::filesystem::path(".");
  std::error_code error;
  std::filesystem::create_directories(parent, error);
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on the chained operator+ here.
  std::string name = ".";
  name.append(destination_.filename().string()).append(".partial-");
  name.append(std::to_string(::getpid()));
  staging_ = parent / name;
  std::filesystem::remove_all(staging_, error);
  if (!std::filesystem::create_directory(staging_, error)) {
    throw InputError(staging_.string() + ": cannot create the folder (" + error.message() + ")");
  }
}

StagedOutputDir::~StagedOutputDir() {
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove_all(staging_, ignored);
}

void StagedOutputDir::Commit() {
  std::filesystem::rename(staging_, destination_);
  committed_ = true;
}

}  // namespace repmon::experiments
