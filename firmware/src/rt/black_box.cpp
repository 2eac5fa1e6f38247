#include "mimetic/firmware/rt/black_box.hpp"

#include <ctime>

#include "mimetic/firmware/build_info.hpp"

namespace mimetic::firmware::rt {

namespace {
// The current UTC time, ISO 8601: "2024-05-01T12:00:00Z", or "20240501T120000Z" for file names.
std::string utcNow(bool compact) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  const std::size_t n = compact ? std::strftime(text, sizeof text, "%Y%m%dT%H%M%SZ", &utc)
                                : std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return std::string(text, n);
}
}  // namespace

std::string blackBoxHeaderLine(const DumpRequest& request, std::string_view reasonName,
                               std::uint64_t firstIndex, std::size_t records) {
  std::string line = "# mimetic ";
  line += version();
  line += " black box: reason " + std::to_string(request.reason);
  if (!reasonName.empty()) {
    line += " (";
    line += reasonName;
    line += ')';
  }
  line += ", requested at record " + std::to_string(request.recordIndex) + " (monotonic " +
          std::to_string(request.monotonicNs) + " ns), written " + utcNow(false);
  if (records == 0) {
    line += ", records none\n";
  } else {
    line += ", records " + std::to_string(firstIndex) + ".." +
            std::to_string(firstIndex + records - 1) + '\n';
  }
  return line;
}

std::string blackBoxFileName(std::string_view prefix, const DumpRequest& request) {
  std::string name(prefix);
  name += '-' + utcNow(true) + "-r" + std::to_string(request.reason) + '-' +
          std::to_string(request.recordIndex) + ".csv";
  return name;
}

}  // namespace mimetic::firmware::rt
