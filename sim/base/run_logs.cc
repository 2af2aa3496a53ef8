#include "sim/base/run_logs.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "sim/base/errors.h"

namespace saa::sim {
namespace fs = std::filesystem;

namespace {
constexpr size_t kBufferBytes = 1 << 16;  // stdio buffer per log: few writes, bounded memory
}  // namespace

CsvLog::CsvLog(const std::string& dir, const std::string& name) {
  if (dir.empty()) return;
  path_ = dir + "/" + name;
  partial_ = dir + "/." + name + ".partial";
  file_ = std::fopen(partial_.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot write " + partial_ + ": " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, kBufferBytes);
}

CsvLog::~CsvLog() {
  if (!file_) return;
  std::fclose(file_);
  std::remove(partial_.c_str());
}

void CsvLog::Append(std::string_view text) {
  if (file_) std::fwrite(text.data(), 1, text.size(), file_);  // errors are sticky: Commit checks them
}

void CsvLog::Commit() {
  if (!file_) return;
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_);
  const int err = errno;
  std::fclose(file_);
  file_ = nullptr;
  if (failed) {
    std::remove(partial_.c_str());
    throw std::runtime_error("cannot write " + partial_ + ": " + std::strerror(err));
  }
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) {
    std::remove(partial_.c_str());
    throw std::runtime_error("cannot rename " + partial_ + " to " + path_ + ": " + ec.message());
  }
}

RunLogs::RunLogs(const std::string& dir, const std::string& option) {
  std::error_code ec;
  const bool made = !dir.empty() && !fs::exists(dir, ec) && fs::create_directories(dir, ec);
  if (!dir.empty() && (ec || !fs::is_directory(dir, ec))) {
    throw InputError(option + " " + dir + ": cannot create the output folder: " +
                     (ec ? ec.message() : "a file of that name exists"));
  }
  try {
    trajectory_.emplace(dir, "trajectory.csv");
    clearance_.emplace(dir, "clearance.csv");
    decisions_.emplace(dir, "decisions.csv");
  } catch (const std::runtime_error& e) {
    trajectory_.reset();  // removes what was opened
    clearance_.reset();
    if (made) fs::remove(dir, ec);
    throw InputError(option + " " + dir + ": the output folder is not writable (" + e.what() + ")");
  }
}

void RunLogs::Commit() {
  trajectory_->Commit();
  clearance_->Commit();
  decisions_->Commit();
}

}  // namespace saa::sim
