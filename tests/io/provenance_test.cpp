// Provenance of reports (io/provenance.hpp): the SHA-256 against the standard's own test
// vectors, the report date and its SOURCE_DATE_EPOCH override, and the provenance line.
#include "acsroute/io/provenance.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <regex>
#include <string>

namespace acsroute {
namespace {

// Restores SOURCE_DATE_EPOCH as it was when the test leaves.
class SourceDateEpoch {
 public:
  SourceDateEpoch() {
    if (const char* v = std::getenv("SOURCE_DATE_EPOCH")) saved_ = v;
  }
  ~SourceDateEpoch() {
    if (saved_)
      setenv("SOURCE_DATE_EPOCH", saved_->c_str(), 1);
    else
      unsetenv("SOURCE_DATE_EPOCH");
  }
  SourceDateEpoch(const SourceDateEpoch&) = delete;
  SourceDateEpoch& operator=(const SourceDateEpoch&) = delete;

 private:
  std::optional<std::string> saved_;
};

TEST(Provenance, Sha256MatchesTheFipsTestVectors) {
  // FIPS 180-2, appendix B.1 and B.2 ("abc", the 448-bit message), and the empty message
  // (NIST's SHA-256 example values).
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // Bytes, not a C string: an embedded NUL is hashed.
  EXPECT_NE(Sha256Hex(std::string("a\0b", 3)), Sha256Hex("a"));
}

TEST(Provenance, ReportDateIsNowOrSourceDateEpoch) {
  const SourceDateEpoch guard;
  setenv("SOURCE_DATE_EPOCH", "0", 1);
  EXPECT_EQ(ReportTimestampUtc(), "1970-01-01T00:00:00Z");
  // 1703980800 = 2024-01-01T00:00:00Z (1704067200: 54 years of 365 days and 13 leap days after
  // 1970-01-01) minus one day.
  setenv("SOURCE_DATE_EPOCH", "1703980800", 1);
  EXPECT_EQ(ReportTimestampUtc(), "2023-12-31T00:00:00Z");
  // Not an integer (or out of range): ignored, the date is now (this century at least).
  for (const char* bad : {"soon", "12x", "-5", "", "99999999999999"}) {
    setenv("SOURCE_DATE_EPOCH", bad, 1);
    const std::string now = ReportTimestampUtc();
    EXPECT_TRUE(std::regex_match(
        now, std::regex("20[0-9]{2}-[01][0-9]-[0-3][0-9]T[0-2][0-9]:[0-5][0-9]:[0-6][0-9]Z")))
        << bad << " -> " << now;
  }
}

TEST(Provenance, LineNamesVersionDateAndEachInputWithItsHash) {
  const SourceDateEpoch guard;
  setenv("SOURCE_DATE_EPOCH", "0", 1);
  EXPECT_EQ(ProvenanceLine({{"scenario", "a.json", "ab12"},
                            {"base scenario", "", "ff"},
                            {"route set", "r.jsonl", ""}}),
            std::string("Made by acsroute ") + ToolVersion() +
                " on 1970-01-01T00:00:00Z from scenario a.json (sha256 ab12), route set r.jsonl");
  EXPECT_EQ(ProvenanceLine({}),
            std::string("Made by acsroute ") + ToolVersion() + " on 1970-01-01T00:00:00Z");
  EXPECT_TRUE(std::regex_match(std::string(ToolVersion()), std::regex("[0-9]+\\.[0-9]+\\.[0-9]+")));
}

}  // namespace
}  // namespace acsroute
