#include "cli/run_log.hpp"

#include "analysis/phase_times.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <streambuf>
#include <sys/ioctl.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace mortise {
namespace {

/// Whole lines to the log file; on a terminal each line also replaces the live line, and a
/// heartbeat (RunLog) redraws that line every second with the phase being timed, so that a long
/// factorization still shows the run alive.
class IterationBuffer final : public std::streambuf {
public:
  IterationBuffer(std::streambuf* file, std::streambuf* terminal)
      : file_(file), terminal_(terminal) {}
  std::atomic<bool> live = false;

  /// Redraws the live line with the time and the current phase (the heartbeat's call).
  void refresh() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (shown_ && std::chrono::steady_clock::now() - drawn_ >= std::chrono::milliseconds(900)) {
      const char* phase = current_phase();
      draw(phase ? std::string("(") + phase + ")" : std::string());
    }
  }
  /// Clears the live line; true if there was one.
  bool clear() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!shown_)
      return false;
    terminal_->sputn("\r\033[K", 4);
    terminal_->pubsync();
    shown_ = false;
    return true;
  }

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
      const std::lock_guard<std::mutex> lock(mutex_);
      if (first == 0) { // a step's first line ("step 3/12  t = 0.25"): the live line's prefix
        step_ = text;
        int step = 0, steps = 0;
        if (std::sscanf(text.c_str(), "step %d/%d", &step, &steps) == 2 && step > 1 &&
            steps >= step) {
          // what is left, at the mean time of the steps done
          step_start_ = seconds_since_start();
          left_ = step_start_ / (step - 1) * (steps - step + 1);
        } else {
          left_ = -1.0;
        }
      }
      last_ = first == 0 ? "" : text;
      if (live) {
        draw("");
        shown_ = true;
      }
      line_.clear();
    }
    return c;
  }

private:
  /// "\r" and "erase to the end of the line" (ANSI), then the step, its last line, the phase
  /// and the time, whole fields that fit the terminal's width (a line that wraps cannot be
  /// replaced): fit_live_line.
  void draw(const std::string& phase) {
    const std::string time =
        "[" + readable_seconds(seconds_since_start()) +
        (left_ >= 0
             ? ", about " +
                   readable_seconds(std::max(0.0, left_ - (seconds_since_start() - step_start_))) +
                   " left"
             : "") +
        "]";
    winsize size{};
    // one column short of the width: a line that fills it makes some terminals wrap
    const std::size_t width =
        ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 1 ? size.ws_col - 1 : 0;
    const std::string shown_text = "\r\033[K" + fit_live_line(step_, last_, phase, time, width);
    terminal_->sputn(shown_text.data(), static_cast<std::streamsize>(shown_text.size()));
    terminal_->pubsync();
    drawn_ = std::chrono::steady_clock::now();
  }

  double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  std::streambuf* file_;
  std::streambuf* terminal_;
  std::string line_; ///< (the writing thread's only)
  std::mutex mutex_; ///< guards what follows and the terminal writes
  std::string step_, last_;
  double left_ = -1.0; ///< the estimate of the time left at the step's start (-1: none yet)
  double step_start_ = 0.0;
  bool shown_ = false; ///< a live line is on the terminal
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), drawn_;
};

/// Writes everything to two buffers (the terminal's stream and the log file). On a terminal it
/// first clears the live line, so that a message does not continue the line of an iteration.
class TeeBuffer final : public std::streambuf {
public:
  TeeBuffer(std::streambuf* first, std::streambuf* second, IterationBuffer* live)
      : first_(first), second_(second), live_(live) {}

protected:
  int overflow(int c) override {
    if (c == traits_type::eof())
      return traits_type::not_eof(c);
    live_->clear();
    const char ch = traits_type::to_char_type(c);
    return first_->sputc(ch) == traits_type::eof() || second_->sputc(ch) == traits_type::eof()
               ? traits_type::eof()
               : c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    live_->clear();
    first_->sputn(s, n);
    return second_->sputn(s, n);
  }
  int sync() override { return first_->pubsync() | second_->pubsync(); }

private:
  std::streambuf* first_;
  std::streambuf* second_;
  IterationBuffer* live_;
};

} // namespace

struct RunLog::Buffers {
  std::ofstream file;
  std::streambuf* cout_buffer = nullptr;
  std::streambuf* cerr_buffer = nullptr;
  std::unique_ptr<IterationBuffer> iterations; // (before the tees, which clear its live line)
  std::unique_ptr<TeeBuffer> out, err;
  std::unique_ptr<std::ostream> iteration_stream;
  // the heartbeat: once a second while a live line is shown
  std::thread heartbeat;
  std::mutex stop_mutex;
  std::condition_variable stop_signal;
  bool stop = false;
};

RunLog::RunLog(const std::string& path, const std::string& header)
    : buffers_(std::make_unique<Buffers>()) {
  Buffers& b = *buffers_;
  b.file.open(path, std::ios::out | std::ios::trunc);
  MORTISE_CHECK(b.file, path << ": cannot create the log file");
  b.file << header << std::flush;
  b.cout_buffer = std::cout.rdbuf();
  b.cerr_buffer = std::cerr.rdbuf();
  b.iterations = std::make_unique<IterationBuffer>(b.file.rdbuf(), b.cout_buffer);
  b.out = std::make_unique<TeeBuffer>(b.cout_buffer, b.file.rdbuf(), b.iterations.get());
  b.err = std::make_unique<TeeBuffer>(b.cerr_buffer, b.file.rdbuf(), b.iterations.get());
  b.iteration_stream = std::make_unique<std::ostream>(b.iterations.get());
  std::cout.flush();
  std::cerr.flush();
  std::cout.rdbuf(b.out.get());
  std::cerr.rdbuf(b.err.get());
}

RunLog::~RunLog() {
  if (buffers_->heartbeat.joinable()) {
    {
      const std::lock_guard<std::mutex> lock(buffers_->stop_mutex);
      buffers_->stop = true;
    }
    buffers_->stop_signal.notify_one();
    buffers_->heartbeat.join();
  }
  end_live_line();
  std::cout.flush();
  std::cerr.flush();
  std::cout.rdbuf(buffers_->cout_buffer);
  std::cerr.rdbuf(buffers_->cerr_buffer);
}

std::ostream& RunLog::iterations(bool live) {
  Buffers& b = *buffers_;
  b.iterations->live = live;
  if (live && !b.heartbeat.joinable())
    b.heartbeat = std::thread([&b] {
      std::unique_lock<std::mutex> lock(b.stop_mutex);
      while (!b.stop_signal.wait_for(lock, std::chrono::seconds(1), [&b] { return b.stop; }))
        b.iterations->refresh();
    });
  return *b.iteration_stream;
}

void RunLog::end_live_line() {
  buffers_->iterations->clear();
}

bool stdout_is_terminal() {
  return isatty(STDOUT_FILENO) == 1;
}

namespace {

/// The runs of `text` between two or more spaces; "iteration" keeps its number.
std::vector<std::string> live_fields(const std::string& text) {
  std::vector<std::string> fields;
  for (std::size_t at = text.find_first_not_of(' '); at != std::string::npos;) {
    const std::size_t end = text.find("  ", at);
    fields.push_back(text.substr(at, end == std::string::npos ? end : end - at));
    at = end == std::string::npos ? end : text.find_first_not_of(' ', end);
  }
  for (std::size_t k = 0; k + 1 < fields.size(); ++k)
    if (fields[k] == "iteration") { // "iteration  3": one field
      fields[k] += " " + fields[k + 1];
      fields.erase(fields.begin() + static_cast<long>(k) + 1);
    }
  return fields;
}

} // namespace

std::string fit_live_line(const std::string& step, const std::string& iteration,
                          const std::string& phase, const std::string& time, std::size_t width) {
  // Every field with its priority (0 first), in the order shown.
  struct Field {
    std::string text;
    int priority;
    bool kept = false;
  };
  std::vector<Field> fields;
  for (std::string& f : live_fields(step))
    fields.push_back({std::move(f), 0});
  const std::vector<std::string> of_iteration = live_fields(iteration);
  for (std::size_t k = 0; k < of_iteration.size(); ++k)
    fields.push_back({of_iteration[k], k < 2 ? 1 : 3});
  if (!phase.empty())
    fields.push_back({phase, 2});
  std::size_t used = time.size();
  for (int priority = 0; priority <= 3; ++priority)
    for (Field& f : fields)
      if (f.priority == priority && (width == 0 || used + 2 + f.text.size() <= width)) {
        f.kept = true;
        used += 2 + f.text.size();
      }
  std::string line;
  for (const Field& f : fields)
    if (f.kept)
      line += f.text + "  ";
  return width != 0 && time.size() > width ? time.substr(0, width) : line + time;
}

} // namespace mortise
