#include "cli/run_log.hpp"

#include "analysis/phase_times.hpp"
#include "geometry/error.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <streambuf>
#include <sys/ioctl.h>
#include <unistd.h>

namespace mortise {
namespace {

/// Writes everything to two buffers.
class TeeBuffer final : public std::streambuf {
public:
  TeeBuffer(std::streambuf* first, std::streambuf* second) : first_(first), second_(second) {}

protected:
  int overflow(int c) override {
    if (c == traits_type::eof())
      return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    return first_->sputc(ch) == traits_type::eof() || second_->sputc(ch) == traits_type::eof()
               ? traits_type::eof()
               : c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    first_->sputn(s, n);
    return second_->sputn(s, n);
  }
  int sync() override { return first_->pubsync() | second_->pubsync(); }

private:
  std::streambuf* first_;
  std::streambuf* second_;
};

/// Whole lines to the log file; on a terminal each line also replaces the live line.
class IterationBuffer final : public std::streambuf {
public:
  IterationBuffer(std::streambuf* file, std::streambuf* terminal)
      : file_(file), terminal_(terminal) {}
  bool live = false;
  bool shown = false; ///< a live line is on the terminal

protected:
  int overflow(int c) override {
    if (c == traits_type::eof())
      return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    line_ += ch;
    if (ch == '\n') {
      file_->sputn(line_.data(), static_cast<std::streamsize>(line_.size()));
      file_->pubsync();
      const std::size_t first = line_.find_first_not_of(' ');
      const std::string text = line_.substr(first, line_.size() - first - 1);
      if (first == 0) // a step's first line ("step 3/12  t = 0.25"): the live line's prefix
        step_ = text;
      if (live) {
        // "\r" and "erase to the end of the line" (ANSI), then the step, the line and the time.
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        std::string shown_text = step_ + (first == 0 ? "" : "  " + text);
        const std::string time = "  [" + readable_seconds(elapsed) + "]";
        // (cut to the terminal's width: a line that wraps cannot be replaced)
        winsize size{};
        if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > time.size() + 1 &&
            shown_text.size() + time.size() + 1 > size.ws_col)
          shown_text.resize(size.ws_col - time.size() - 1);
        shown_text = "\r\033[K" + shown_text + time;
        terminal_->sputn(shown_text.data(), static_cast<std::streamsize>(shown_text.size()));
        terminal_->pubsync();
        shown = true;
      }
      line_.clear();
    }
    return c;
  }

private:
  std::streambuf* file_;
  std::streambuf* terminal_;
  std::string line_, step_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

} // namespace

struct RunLog::Buffers {
  std::ofstream file;
  std::streambuf* cout_buffer = nullptr;
  std::streambuf* cerr_buffer = nullptr;
  std::unique_ptr<TeeBuffer> out, err;
  std::unique_ptr<IterationBuffer> iterations;
  std::unique_ptr<std::ostream> iteration_stream;
};

RunLog::RunLog(const std::string& path, const std::string& header)
    : buffers_(std::make_unique<Buffers>()) {
  Buffers& b = *buffers_;
  b.file.open(path, std::ios::out | std::ios::trunc);
  MORTISE_CHECK(b.file, path << ": cannot create the log file");
  b.file << header << std::flush;
  b.cout_buffer = std::cout.rdbuf();
  b.cerr_buffer = std::cerr.rdbuf();
  b.out = std::make_unique<TeeBuffer>(b.cout_buffer, b.file.rdbuf());
  b.err = std::make_unique<TeeBuffer>(b.cerr_buffer, b.file.rdbuf());
  b.iterations = std::make_unique<IterationBuffer>(b.file.rdbuf(), b.cout_buffer);
  b.iteration_stream = std::make_unique<std::ostream>(b.iterations.get());
  std::cout.flush();
  std::cerr.flush();
  std::cout.rdbuf(b.out.get());
  std::cerr.rdbuf(b.err.get());
}

RunLog::~RunLog() {
  end_live_line();
  std::cout.flush();
  std::cerr.flush();
  std::cout.rdbuf(buffers_->cout_buffer);
  std::cerr.rdbuf(buffers_->cerr_buffer);
}

std::ostream& RunLog::iterations(bool live) {
  buffers_->iterations->live = live;
  return *buffers_->iteration_stream;
}

void RunLog::end_live_line() {
  IterationBuffer& b = *buffers_->iterations;
  if (!b.shown)
    return;
  buffers_->cout_buffer->sputn("\r\033[K", 4);
  buffers_->cout_buffer->pubsync();
  b.shown = false;
}

bool stdout_is_terminal() {
  return isatty(STDOUT_FILENO) == 1;
}

} // namespace mortise
