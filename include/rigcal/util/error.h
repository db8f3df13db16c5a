// Error types and programmer-error checks shared by every rigcal module.
//
// Two kinds of failure:
//  - InputError: the user's data or files are unusable (bad YAML, missing
//    folder, ...). The CLI prints what() as one line and exits with
//    ExitCode::kBadInput. The message always names the file, the field and
//    what is expected.
//  - CheckError: a violated precondition inside rigcal (a bug or a misuse of
//    the library API). Thrown by the RIGCAL_CHECK macros with file:line.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace rigcal {

// Process exit statuses of the rigcal command line (README, "Exit status").
enum class ExitCode : int {
  kOk = 0,
  kInternalError = 1,  // a bug: an unexpected exception escaped
  kBadInput = 2,       // bad usage or unusable input; nothing written
  kUnobservable = 3,   // data cannot determine the extrinsics
};

// Unusable user input. `file` is the offending path (may be empty for
// command-line values), `field` the key or item inside it (may be empty),
// `problem` says what is wrong and what is expected.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string problem);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string field_;
  std::string problem_;
};

// Violated internal precondition (programmer error).
class CheckError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
[[noreturn]] void ThrowCheckFailure(const char* file, int line, const std::string& what);
}  // namespace internal

}  // namespace rigcal

// RIGCAL_CHECK(cond) << "context";  throws rigcal::CheckError with file:line.
#define RIGCAL_CHECK(cond)                                                              \
  if (cond) {                                                                           \
  } else                                                                                \
    ::rigcal::internal::CheckMessage(__FILE__, __LINE__, "Check failed: " #cond " ")

#define RIGCAL_CHECK_OP(a, op, b) \
  RIGCAL_CHECK((a)op(b)) << "(" << (a) << " vs " << (b) << ") "
#define RIGCAL_CHECK_EQ(a, b) RIGCAL_CHECK_OP(a, ==, b)
#define RIGCAL_CHECK_NE(a, b) RIGCAL_CHECK_OP(a, !=, b)
#define RIGCAL_CHECK_LT(a, b) RIGCAL_CHECK_OP(a, <, b)
#define RIGCAL_CHECK_LE(a, b) RIGCAL_CHECK_OP(a, <=, b)
#define RIGCAL_CHECK_GT(a, b) RIGCAL_CHECK_OP(a, >, b)
#define RIGCAL_CHECK_GE(a, b) RIGCAL_CHECK_OP(a, >=, b)

namespace rigcal::internal {

// Collects a streamed message and throws CheckError when destroyed at the end
// of the full expression.
class CheckMessage {
 public:
  CheckMessage(const char* file, int line, const char* prefix)
      : file_(file), line_(line) {
    stream_ << prefix;
  }
  CheckMessage(const CheckMessage&) = delete;
  CheckMessage& operator=(const CheckMessage&) = delete;
  [[noreturn]] ~CheckMessage() noexcept(false) { ThrowCheckFailure(file_, line_, stream_.str()); }
  template <typename T>
  CheckMessage& operator<<(const T& value) {
    stream_ << value;
    return *this;
  }

 private:
  const char* file_;
  int line_;
  std::ostringstream stream_;
};

}  // namespace rigcal::internal
