// Malformed, missing and unsupported URDF descriptions: the loader throws vamm::Error naming the
// source and the reason, and never crashes or hangs (issue: reliability, must-have 2).
#include <catch2/catch.hpp>
#include <string>

#include "vamm/urdf.hpp"

namespace {

const std::string kData = std::string(VAMM_SOURCE_DIR) + "/tests/data/reliability/";
const std::string kGen3 = std::string(VAMM_SOURCE_DIR) + "/sim/models/gen3/gen3.urdf";

// A one-joint robot whose joint element is `joint_body` (parent base_link, child tool_frame).
std::string one_joint(const std::string& type, const std::string& joint_body) {
  return "<robot name=\"r\"><link name=\"base_link\"/><link name=\"tool_frame\"/><joint name=\"j\" type=\"" +
         type + "\"><parent link=\"base_link\"/><child link=\"tool_frame\"/>" + joint_body +
         "</joint></robot>";
}

const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

using Catch::Matchers::Contains;

void require_file_error(const std::string& file, const std::string& reason) {
  const std::string path = kData + file;
  REQUIRE_THROWS_WITH(vamm::urdf::chain_from_file(path, "base_link", "tool_frame"),
                      Contains(path) && Contains(reason));
}

void require_string_error(const std::string& xml, const std::string& reason,
                          const std::string& tip = "tool_frame", const std::string& root = "base_link") {
  REQUIRE_THROWS_WITH(vamm::urdf::chain_from_string(xml, root, tip),
                      Contains("<string>") && Contains(reason));
}

}  // namespace

TEST_CASE("a missing file is named in the error") {
  require_file_error("does_not_exist.urdf", "missing file");
}

TEST_CASE("truncated XML and binary garbage are parse failures naming the file") {
  require_file_error("truncated.urdf", "parse failure");
  // Its byte 17 (0xe7) is a 3-byte lead that 'b' follows.
  require_file_error("binary_garbage.urdf", "not UTF-8 text: byte 17 ");
  require_string_error("", "parse failure");
}

TEST_CASE("text that is not UTF-8 is refused at the first malformed byte, before the XML parser reads it") {
  const std::string valid = one_joint("revolute", "<axis xyz=\"0 0 1\"/>" + kLimit);
  // RFC 3629's sequences of 2, 3 and 4 bytes (e acute, the euro sign, U+1D11E) load in a comment.
  const std::string comment = "<!-- \xc3\xa9 \xe2\x82\xac \xf0\x9d\x84\x9e -->";
  REQUIRE(vamm::urdf::chain_from_string(comment + valid, "base_link", "tool_frame").joints() == 1);
  // Each malformed sequence after the 5-byte prefix "<!-- ": the offset named is the prefix's end.
  const char* const malformed[] = {
      "\xc3",              // a lead byte at the end of the text
      "\xf3\xf3\xf3\xf3",  // lead bytes where continuations belong (what the fuzzer found)
      "\x80",              // a continuation byte with no lead
      "\xc0\xaf",          // an overlong '/'
      "\xed\xa0\x80",      // a UTF-16 surrogate, U+D800
      "\xf4\x90\x80\x80",  // above U+10FFFF
      "\xff",              // never in UTF-8
  };
  for (const char* bytes : malformed) {
    INFO(bytes);
    require_string_error("<!-- " + std::string(bytes) + " -->" + valid, "not UTF-8 text: byte 5 ");
  }
}

TEST_CASE("a floating joint is refused as unsupported, naming the joint and its type") {
  require_file_error("floating_joint.urdf", "joint 'free' has unsupported type floating");
  require_string_error(one_joint("planar", ""), "unsupported type planar");
}

TEST_CASE("a joint that is its own parent ends in an error, not an endless walk") {
  require_file_error("self_loop.urdf", "form a cycle");
}

TEST_CASE("wrong link names are named in the error") {
  REQUIRE_THROWS_WITH(vamm::urdf::chain_from_file(kGen3, "base_link", "no_such_link"),
                      Contains(kGen3) && Contains("unknown link 'no_such_link'"));
  REQUIRE_THROWS_WITH(vamm::urdf::chain_from_file(kGen3, "no_such_root", "tool_frame"),
                      Contains("unknown link 'no_such_root'"));
  // Reversed root and tip: the tip does not descend from the root.
  REQUIRE_THROWS_WITH(vamm::urdf::chain_from_file(kGen3, "tool_frame", "base_link"),
                      Contains("does not descend"));
  // Only fixed joints between the two links.
  REQUIRE_THROWS_WITH(vamm::urdf::chain_from_file(kGen3, "bracelet_link", "tool_frame"),
                      Contains("no moving joint"));
}

TEST_CASE("a fixed-size chain refuses a description with another joint count") {
  REQUIRE_THROWS_WITH((vamm::urdf::chain_from_file<double, 6>(kGen3, "base_link", "tool_frame")),
                      Contains("7 moving joints, expected 6"));
  REQUIRE_NOTHROW(vamm::urdf::chain_from_file<double, 7>(kGen3, "base_link", "tool_frame"));
}

TEST_CASE("joint values the chain cannot use are refused with the reason") {
  require_string_error(one_joint("revolute", "<axis xyz=\"0 0 0\"/>" + kLimit), "zero axis");
  require_string_error(one_joint("revolute",
                                 "<axis xyz=\"0 0 1\"/><limit lower=\"1\" upper=\"-1\" effort=\"1\" "
                                 "velocity=\"1\"/>"),
                       "lower limit above upper limit");
  // A non-finite origin either fails to parse or fails the chain's validation: an error either way.
  REQUIRE_THROWS_AS(vamm::urdf::chain_from_string(
                        one_joint("revolute", "<origin xyz=\"nan 0 0\"/><axis xyz=\"0 0 1\"/>" + kLimit),
                        "base_link", "tool_frame"),
                    vamm::Error);
  REQUIRE_THROWS_AS(
      vamm::urdf::chain_from_string(
          one_joint("revolute", "<origin xyz=\"0 0 0\" rpy=\"inf 0 0\"/><axis xyz=\"0 0 1\"/>" + kLimit),
          "base_link", "tool_frame"),
      vamm::Error);
}

TEST_CASE("a well-formed one-joint description loads, so the errors above are specific") {
  const vamm::ChainXd chain = vamm::urdf::chain_from_string(
      one_joint("revolute", "<axis xyz=\"0 0 1\"/>" + kLimit), "base_link", "tool_frame");
  REQUIRE(chain.joints() == 1);
  REQUIRE(chain.upper_limits()(0) == 1.0);
}
