#include "mimetic/firmware/shell/line_assembler.hpp"

#include <stdexcept>

namespace mimetic::firmware::shell {

namespace {
constexpr char kEsc = '\x1b';
constexpr char kBackspace = '\x08';
constexpr char kDel = '\x7f';
}  // namespace

LineAssembler::LineAssembler(std::size_t maxLength) : maxLength_(maxLength) {
  if (maxLength == 0) throw std::invalid_argument("shell: maxLineLength must be > 0");
  buffer_.reserve(maxLength);
}

void LineAssembler::reset() noexcept {
  buffer_.clear();
  length_ = 0;
  complete_ = false;
  lastWasCr_ = false;
  escape_ = Escape::None;
}

LineAssembler::Event LineAssembler::feed(char byte, std::string* echo, std::string_view newline) {
  if (complete_) {
    buffer_.clear();
    length_ = 0;
    complete_ = false;
  }
  const bool afterCr = lastWasCr_;
  lastWasCr_ = false;
  const auto u = static_cast<unsigned char>(byte);

  if (byte == '\r' || byte == '\n') {
    escape_ = Escape::None;                           // a line end aborts a broken escape sequence
    if (byte == '\n' && afterCr) return Event::None;  // the LF of a CRLF
    lastWasCr_ = byte == '\r';
    if (echo != nullptr) echo->append(newline);
    if (length_ > maxLength_) {
      overlongLength_ = length_;
      buffer_.clear();
      length_ = 0;
      return Event::Overlong;
    }
    complete_ = true;
    return Event::Line;
  }

  switch (escape_) {
    case Escape::Started:
      // ESC [ ... (CSI) and ESC O x (SS3) are multi-byte; any other byte ends an Alt+key pair.
      escape_ = byte == '[' ? Escape::Csi : byte == 'O' ? Escape::Ss3 : Escape::None;
      return Event::None;
    case Escape::Csi:
      if (u >= 0x40 && u <= 0x7e) escape_ = Escape::None;  // the final byte
      return Event::None;
    case Escape::Ss3:
      escape_ = Escape::None;
      return Event::None;
    case Escape::None:
      break;
  }

  if (byte == kEsc) {
    escape_ = Escape::Started;
    return Event::None;
  }
  if (byte == kBackspace || byte == kDel) {
    // Past the limit the line is already lost; erasing cannot bring it back under.
    if (length_ > 0 && length_ <= maxLength_) {
      buffer_.pop_back();
      --length_;
      if (echo != nullptr) echo->append("\b \b");
    }
    return Event::None;
  }
  if (u < 0x20) return Event::None;  // other control bytes (NUL, TAB, Ctrl-C, ...)

  ++length_;
  if (length_ <= maxLength_) {
    buffer_.push_back(byte);
    if (echo != nullptr) echo->push_back(byte);
  }
  return Event::None;
}

}  // namespace mimetic::firmware::shell
