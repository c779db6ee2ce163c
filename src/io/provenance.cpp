#include "acsroute/io/provenance.hpp"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <charconv>
#include <cstdlib>
#include <ctime>
#include <stdexcept>
#include <string>

#ifndef ACSROUTE_VERSION_STRING
#error "ACSROUTE_VERSION_STRING must be defined by the build (CMakeLists.txt)"
#endif

namespace acsroute {

const char* ToolVersion() { return ACSROUTE_VERSION_STRING; }

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  // EVP_Digest: the one-shot form of the OpenSSL 3 digest API (no context to manage).
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &size, EVP_sha256(), nullptr) != 1 ||
      size != 32)
    throw std::runtime_error("SHA-256: OpenSSL's EVP_Digest failed");
  std::string hex;
  hex.reserve(64);
  for (unsigned int i = 0; i < size; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

std::string ReportTimestampUtc() {
  std::time_t t = std::time(nullptr);
  if (const char* env = std::getenv("SOURCE_DATE_EPOCH"); env != nullptr && *env != '\0') {
    long long v = 0;
    const char* end = env + std::char_traits<char>::length(env);
    const auto [ptr, ec] = std::from_chars(env, end, v);
    // Years 1970..9999 only: gmtime and the 4-digit year format stay valid.
    if (ec == std::errc() && ptr == end && v >= 0 && v <= 253402300799LL)
      t = static_cast<std::time_t>(v);
  }
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec);
}

std::string ProvenanceLine(const std::vector<InputProvenance>& inputs) {
  std::string line = fmt::format("Made by acsroute {} on {}", ToolVersion(), ReportTimestampUtc());
  bool first = true;
  for (const InputProvenance& in : inputs) {
    if (in.path.empty()) continue;
    line += first ? " from " : ", ";
    first = false;
    line += in.role.empty() ? in.path : in.role + " " + in.path;
    if (!in.sha256.empty()) line += " (sha256 " + in.sha256 + ")";
  }
  return line;
}

}  // namespace acsroute
