#pragma once
// Turns the raw bytes a terminal sends into command lines: CR, LF and CRLF end a line (the LF of
// a CRLF is swallowed, so each key press gives one line); backspace (0x08) and DEL (0x7f) erase
// the last character; other control bytes and terminal escape sequences (arrow keys: ESC [ A,
// ESC O P, ...) are ignored. A line longer than the limit is not truncated into a command: it is
// reported as overlong once its end arrives. Not real-time safe (echo appends to a string);
// allocation-free after construction as long as the caller's echo string has capacity.

#include <cstddef>
#include <string>
#include <string_view>

namespace mimetic::firmware::shell {

class LineAssembler {
 public:
  /// What one byte completed.
  enum class Event {
    None,      ///< nothing yet
    Line,      ///< a line ended; read it with line() (empty for an empty line)
    Overlong,  ///< a line ended that exceeded maxLength; its length is overlongLength()
  };

  /// `maxLength` bytes per line (> 0; throws std::invalid_argument otherwise).
  explicit LineAssembler(std::size_t maxLength);

  /// Feeds one byte. If `echo` is not null, appends what a terminal should display: the byte
  /// itself for printable input, "\b \b" for an erase that removed something, `newline` at the
  /// end of a line. Nothing is echoed for input past the limit.
  Event feed(char byte, std::string* echo, std::string_view newline = "\r\n");

  /// The line completed by the last feed() that returned Event::Line; valid until the next feed().
  std::string_view line() const noexcept { return complete_ ? std::string_view(buffer_) : ""; }
  /// Length in bytes of the line reported by the last Event::Overlong.
  std::size_t overlongLength() const noexcept { return overlongLength_; }
  /// The line typed so far (not yet ended).
  std::string_view partial() const noexcept { return complete_ ? "" : std::string_view(buffer_); }
  std::size_t maxLength() const noexcept { return maxLength_; }
  /// Forgets the partial line and any escape sequence in progress.
  void reset() noexcept;

 private:
  enum class Escape { None, Started, Csi, Ss3 };

  std::size_t maxLength_;
  std::string buffer_;
  std::size_t length_ = 0;  // bytes typed in this line, counting those past the limit
  std::size_t overlongLength_ = 0;
  bool complete_ = false;
  bool lastWasCr_ = false;
  Escape escape_ = Escape::None;
};

}  // namespace mimetic::firmware::shell
