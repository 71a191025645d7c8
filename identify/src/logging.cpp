#include <glog/logging.h>

#include <mutex>

#include "pneumo/identify/identify.hpp"

namespace pneumo::identify {

void InitSolverLogging(const char* program) {
  static std::once_flag once;
  std::call_once(once, [program] {
    if (google::IsGoogleLoggingInitialized()) return;
    // To stderr only (no log files in /tmp), errors only: Ceres' progress and warnings are not
    // for pneumo's users, and its errors are caught at the readers before they arise.
    FLAGS_logtostderr = true;
    FLAGS_minloglevel = google::GLOG_ERROR;
    google::InitGoogleLogging(program);
  });
}

}  // namespace pneumo::identify
