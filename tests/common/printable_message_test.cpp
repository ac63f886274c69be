// printable_message (common/input_file.h): main's error line is one printable line whatever a user's name or value
// put into the message (the probe of 2026-12-25 found block names with terminal sequences echoed raw, 20 kB long).
#include <catch2/catch.hpp>

#include <string>

#include "common/input_file.h"

TEST_CASE("printable_message: control characters escaped, UTF-8 kept, long messages cut", "[input]") {
  using vasotone::printable_message;
  CHECK(printable_message("plain text: 1.5 mmHg") == "plain text: 1.5 mmHg");
  CHECK(printable_message("a\nb\tc\x1b[31md\x7f") == "a\\x0ab\\x09c\\x1b[31md\\x7f");
  CHECK(printable_message("τ̄_b ≤ 1 Pa") == "τ̄_b ≤ 1 Pa");  // UTF-8 is printable
  const std::string cut = printable_message(std::string(5000, 'B'), 100);
  CHECK(cut == std::string(100, 'B') + "... (4900 more bytes)");
  // A cut never splits a UTF-8 character: the whole of "é" (2 bytes) is kept.
  CHECK(printable_message(std::string(99, 'x') + "é" + "yy", 100) == std::string(99, 'x') + "é... (2 more bytes)");
  CHECK(printable_message("") == "");
}

// Probe 2026-12-25 (fourth session), D12: bytes that are not UTF-8 (a Latin-1 name, 0xff in a --set key) were echoed
// raw, so the error line was not valid UTF-8; they are escaped like control characters, and well-formed UTF-8 of
// every length is kept.
TEST_CASE("printable_message: bytes that are not well-formed UTF-8 escaped", "[input]") {
  using vasotone::printable_message;
  CHECK(printable_message("heart.\xff=70") == "heart.\\xff=70");
  CHECK(printable_message("caf\xe9 au lait") == "caf\\xe9 au lait");       // Latin-1 é
  CHECK(printable_message("\xc3") == "\\xc3");                             // a sequence cut short at the end
  CHECK(printable_message("\xc3(") == "\\xc3(");                           // a lead byte without continuation
  CHECK(printable_message("\x80 lone") == "\\x80 lone");                   // a continuation byte alone
  CHECK(printable_message("\xc0\xaf") == "\\xc0\\xaf");                    // overlong '/'
  CHECK(printable_message("\xed\xa0\x80") == "\\xed\\xa0\\x80");           // a UTF-16 surrogate
  CHECK(printable_message("\xf4\x90\x80\x80") == "\\xf4\\x90\\x80\\x80");  // beyond U+10FFFF
  CHECK(printable_message("\xc2\x9b[2J") == "\\xc2\\x9b[2J");              // U+009B, a terminal's CSI
  CHECK(printable_message("\xc2\xa0\xe2\x82\xac\xf0\x9f\x98\x80") == "\xc2\xa0\xe2\x82\xac\xf0\x9f\x98\x80");  // kept
}
