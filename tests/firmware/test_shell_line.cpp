// The line assembler's edge cases (line endings, erase, control bytes, escape sequences, the
// length limit, echo) and Shell::feedBytes, which joins it to handleLine.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "mimetic/firmware/shell/line_assembler.hpp"
#include "mimetic/firmware/shell/shell.hpp"

namespace mimetic::firmware::shell {
namespace {

/// Everything `bytes` completes: lines as typed, overlong ones as "<overlong N>".
std::vector<std::string> lines(LineAssembler& a, std::string_view bytes,
                               std::string* echo = nullptr) {
  std::vector<std::string> out;
  for (const char c : bytes) {
    switch (a.feed(c, echo)) {
      case LineAssembler::Event::Line:
        out.emplace_back(a.line());
        break;
      case LineAssembler::Event::Overlong:
        out.push_back("<overlong " + std::to_string(a.overlongLength()) + ">");
        break;
      case LineAssembler::Event::None:
        break;
    }
  }
  return out;
}

using Lines = std::vector<std::string>;

TEST(LineAssembler, LineEndings) {
  LineAssembler a(32);
  EXPECT_EQ(lines(a, "lf\n"), Lines{"lf"});
  EXPECT_EQ(lines(a, "cr\r"), Lines{"cr"});
  EXPECT_EQ(lines(a, "crlf\r\n"), Lines{"crlf"});
  EXPECT_EQ(lines(a, "a\r\rb\n\n"), (Lines{"a", "", "b", ""}));
  EXPECT_EQ(lines(a, "lfcr\n\r"), (Lines{"lfcr", ""}));  // LF CR is two line ends
}

TEST(LineAssembler, CrlfSplitAcrossFeeds) {
  LineAssembler a(32);
  EXPECT_EQ(lines(a, "status\r"), Lines{"status"});
  EXPECT_EQ(lines(a, "\nbus\n"), Lines{"bus"});  // the LF belongs to the CR before it
}

TEST(LineAssembler, PartialLineWaits) {
  LineAssembler a(32);
  EXPECT_TRUE(lines(a, "joi").empty());
  EXPECT_EQ(a.partial(), "joi");
  EXPECT_EQ(lines(a, "nts\n"), Lines{"joints"});
  EXPECT_EQ(a.partial(), "");
}

TEST(LineAssembler, BackspaceAndDelErase) {
  LineAssembler a(32);
  EXPECT_EQ(lines(a, "jonx\bts\n"), Lines{"jonts"});
  EXPECT_EQ(lines(a,
                  "jo\x7f\x7f"
                  "joints\n"),
            Lines{"joints"});
  EXPECT_EQ(lines(a,
                  "\b\b\x7f"
                  "ft\n"),
            Lines{"ft"});  // erasing an empty line does nothing
}

TEST(LineAssembler, EraseEchoesOnlyWhenSomethingWasErased) {
  LineAssembler a(32);
  std::string echo;
  lines(a, "\bab\b\n", &echo);
  EXPECT_EQ(echo, "ab\b \b\r\n");
}

TEST(LineAssembler, OtherControlBytesAreIgnored) {
  LineAssembler a(32);
  EXPECT_EQ(lines(a, std::string("b\0u\ts\x03\x07\x15\n", 9)), Lines{"bus"});
}

TEST(LineAssembler, EscapeSequencesAreIgnored) {
  LineAssembler a(32);
  EXPECT_EQ(lines(a, "st\x1b[Aatus\n"), Lines{"status"});  // up arrow
  EXPECT_EQ(lines(a, "f\x1b[1;5Ct\n"), Lines{"ft"});       // ctrl+right
  EXPECT_EQ(lines(a, "b\x1bOPus\n"), Lines{"bus"});        // F1 (SS3)
  EXPECT_EQ(lines(a, "lo\x1bxop\n"), Lines{"loop"});       // alt+x
  EXPECT_EQ(lines(a, "arm\x1b[\n"), Lines{"arm"});         // a line end aborts it
  EXPECT_EQ(lines(a, "ok\n"), Lines{"ok"});
}

TEST(LineAssembler, LineAtTheLimitIsAccepted) {
  LineAssembler a(4);
  EXPECT_EQ(lines(a, "abcd\n"), Lines{"abcd"});
}

TEST(LineAssembler, OverlongLineIsReportedAtItsEndThenInputRecovers) {
  LineAssembler a(4);
  EXPECT_EQ(lines(a, "abcdefg"), Lines{});
  EXPECT_EQ(lines(a, "\r\nbus\n"), (Lines{"<overlong 7>", "bus"}));
}

TEST(LineAssembler, EraseDoesNotRescueAnOverlongLine) {
  LineAssembler a(4);
  EXPECT_EQ(lines(a, "abcdef\b\b\b\n"), Lines{"<overlong 6>"});
}

TEST(LineAssembler, EchoStopsAtTheLimit) {
  LineAssembler a(4);
  std::string echo;
  lines(a, "abcdefg\r", &echo);
  EXPECT_EQ(echo, "abcd\r\n");
}

TEST(LineAssembler, NoEchoWithoutABuffer) {
  LineAssembler a(8);
  EXPECT_EQ(lines(a, "abc\n", nullptr), Lines{"abc"});  // and nothing dereferenced
}

TEST(LineAssembler, EchoUsesTheGivenNewline) {
  LineAssembler a(8);
  std::string echo;
  a.feed('x', &echo, "\n");
  a.feed('\r', &echo, "\n");
  EXPECT_EQ(echo, "x\n");
}

TEST(LineAssembler, ResetForgetsThePartialLine) {
  LineAssembler a(8);
  lines(a, "abc\x1b[");
  a.reset();
  EXPECT_EQ(lines(a, "Ad\n"), Lines{"Ad"});  // 'A' is no longer an escape's final byte
}

TEST(LineAssembler, ZeroLimitIsRejected) {
  EXPECT_THROW(LineAssembler(0), std::invalid_argument);
}

class NullBackend : public ShellBackend {
 public:
  void describe(Topic topic, std::string& out) override { out = std::string(topicName(topic)); }
  void gains(std::vector<GainInfo>& out) override { out.clear(); }
  ActionResult setGain(std::string_view, double) override { return ActionResult::success(); }
  ActionResult setMode(Mode) override { return ActionResult::success(); }
  ActionResult estop() override { return ActionResult::success(); }
  ActionResult reset() override { return ActionResult::success(); }
  ActionResult recordStart() override { return ActionResult::success(); }
  ActionResult recordStop() override { return ActionResult::success(); }
};

TEST(ShellFeedBytes, RepliesWithCrlfAndPromptsAfterEachLine) {
  NullBackend b;
  ShellConfig c;
  c.echo = false;
  Shell shell(b, c);
  std::string out;
  EXPECT_EQ(shell.feedBytes("bus\r\n\r\njonts\n", out), 3U);
  EXPECT_EQ(out,
            "bus\r\nmimetic> "
            "mimetic> "
            "error: unknown command 'jonts' (try 'help')\r\nmimetic> ");
}

TEST(ShellFeedBytes, LineSplitAcrossReads) {
  NullBackend b;
  ShellConfig c;
  c.echo = false;
  Shell shell(b, c);
  std::string out;
  EXPECT_EQ(shell.feedBytes("f", out), 0U);
  EXPECT_EQ(out, "");
  EXPECT_EQ(shell.feedBytes("t\r", out), 1U);
  EXPECT_EQ(out, "ft\r\nmimetic> ");
}

TEST(ShellFeedBytes, EchoesTypedCharacters) {
  NullBackend b;
  Shell shell(b, ShellConfig{});  // echo and CRLF on by default
  std::string out;
  shell.feedBytes(
      "fx\x7f"
      "t\r",
      out);
  EXPECT_EQ(out, "fx\b \bt\r\nft\r\nmimetic> ");
}

TEST(ShellFeedBytes, PlainNewlinesWhenCrlfIsOff) {
  NullBackend b;
  ShellConfig c;
  c.crlf = false;
  Shell shell(b, c);
  std::string out;
  shell.feedBytes("ft\n", out);
  EXPECT_EQ(out, "ft\nft\nmimetic> ");
}

TEST(ShellFeedBytes, OverlongLineGivesOneErrorAndAPrompt) {
  NullBackend b;
  ShellConfig c;
  c.echo = false;
  c.maxLineLength = 8;
  Shell shell(b, c);
  std::string out;
  EXPECT_EQ(shell.feedBytes("status status\n", out), 1U);
  EXPECT_EQ(out, "error: line too long (13 bytes, limit 8) (try 'help')\r\nmimetic> ");
}

}  // namespace
}  // namespace mimetic::firmware::shell
