#pragma once
// Record and replay of DAQ frames.
//
//   RecordingDaq<B>  wraps any backend: every read (and the D/A frame of that cycle) goes to a
//                    buffer preallocated at construction; save() writes it as CSV, outside the
//                    cycle. Frames beyond the capacity are counted in dropped(), not stored.
//   ReplayDaq        plays a recording back: read() returns the recorded A/D frames in order;
//                    write() is captured and either compared with the recorded D/A frame or
//                    ignored. Past the last frame, read() returns false with every sample
//                    kStale (the last recorded codes held), never anything undefined.
//                    current_out() is the recorded D/A frame of the latest read, to send to
//                    another backend: a recording played back open loop as the commands.
//
// File format (CSV, text, one header line, one row per read):
//
//   frame,ai0[rad;12;-10;10],ai0.status,ai1[...],ai1.status,...,ao0[V;12;-10;10],ao0.status,...
//   0,2048,ok,2050,ok,...,2047,ok
//   1,2049,ok,4095,saturated,...,2047,ok
//
//   * Lines starting with '#' and blank lines are ignored anywhere.
//   * Header: "frame", then per A/D channel k = 0, 1, ... the pair `ai<k>[<unit>;<bits>;<min>;
//     <max>]`, `ai<k>.status`, then the same for the D/A channels as `ao<k>`. The unit may be
//     empty and contains none of `,;[]`; min and max are written with 17 significant digits, so
//     descriptors round-trip exactly.
//   * Row n: frame number n (from 0, consecutive), then per channel the raw code (an integer in
//     0 .. 2^bits − 1) and its status: ok, stale, saturated or error.
//   * The D/A fields of row n are the last write after read n (before read n + 1). A cycle that
//     did not write shows what the D/A held: the previous write, or code 0 `stale` before any.
//     Replay compares a write with the row of the latest read, so one write per cycle.
//
// Parsing and file I/O happen in constructors and save() (which allocate and throw,
// std::runtime_error naming the file and line); read()/write() only copy preallocated frames.

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <istream>
#include <memory>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/io/daq.hpp"

namespace runtime::io {

// Writes a recording (rows of channels_in + channels_out samples) in the format above.
inline void write_recording_csv(std::ostream& os, std::span<const ChannelDescriptor> in,
                                std::span<const ChannelDescriptor> out, std::span<const Counts> rows) {
  auto header = [&](const char* prefix, std::span<const ChannelDescriptor> chans) {
    char buf[128];
    for (std::size_t k = 0; k < chans.size(); ++k) {
      const std::string_view unit = chans[k].unit ? chans[k].unit : "";
      if (unit.find_first_of(",;[]\n\r") != std::string_view::npos)
        throw std::runtime_error("recording: unit '" + std::string(unit) + "' contains one of ,;[] or a newline");
      std::snprintf(buf, sizeof buf, ";%d;%.17g;%.17g]", chans[k].bits, chans[k].min, chans[k].max);
      os << ',' << prefix << k << '[' << unit << buf << ',' << prefix << k << ".status";
    }
  };
  os << "frame";
  header("ai", in);
  header("ao", out);
  os << '\n';
  const std::size_t width = in.size() + out.size();
  for (std::size_t n = 0; width != 0 && n < rows.size() / width; ++n) {
    os << n;
    for (std::size_t i = 0; i < width; ++i) os << ',' << rows[n * width + i].counts << ',' << to_string(rows[n * width + i].status);
    os << '\n';
  }
}

template <DaqBackend Backend>
class RecordingDaq {
 public:
  // `backend` is referenced, not owned. Allocates room for `capacity` frames here.
  RecordingDaq(Backend& backend, std::size_t capacity)
      : backend_(backend),
        n_in_(backend.channels_in().size()),
        n_out_(backend.channels_out().size()),
        capacity_(capacity),
        rows_(capacity * (n_in_ + n_out_)),
        held_(n_out_, Counts{0, SampleStatus::kStale}) {}

  std::span<const ChannelDescriptor> channels_in() const noexcept { return backend_.channels_in(); }
  std::span<const ChannelDescriptor> channels_out() const noexcept { return backend_.channels_out(); }
  const char* error() const noexcept { return backend_.error(); }

  bool read(std::span<Counts> in) noexcept {
    const bool ok = backend_.read(in);
    if (in.size() != n_in_) return ok;  // refused by the backend: nothing to record
    if (frames_ == capacity_) {
      ++dropped_;
      open_ = false;
      return ok;
    }
    Counts* row = rows_.data() + frames_ * (n_in_ + n_out_);
    std::copy(in.begin(), in.end(), row);
    std::copy(held_.begin(), held_.end(), row + n_in_);
    ++frames_;
    open_ = true;
    return ok;
  }

  bool write(std::span<const Counts> out) noexcept {
    const bool ok = backend_.write(out);
    if (out.size() != n_out_) return ok;
    std::copy(out.begin(), out.end(), held_.begin());
    if (open_) std::copy(out.begin(), out.end(), rows_.data() + (frames_ - 1) * (n_in_ + n_out_) + n_in_);
    return ok;
  }

  std::size_t frames() const noexcept { return frames_; }
  std::size_t dropped() const noexcept { return dropped_; }
  std::span<const Counts> frame_in(std::size_t n) const noexcept { return {rows_.data() + n * (n_in_ + n_out_), n_in_}; }
  std::span<const Counts> frame_out(std::size_t n) const noexcept {
    return {rows_.data() + n * (n_in_ + n_out_) + n_in_, n_out_};
  }
  Backend& backend() noexcept { return backend_; }

  void clear() noexcept {
    frames_ = dropped_ = 0;
    open_ = false;
    std::fill(held_.begin(), held_.end(), Counts{0, SampleStatus::kStale});
  }

  // Outside the cycle. Throws std::runtime_error if the file cannot be written.
  void save(const std::string& path) const {
    std::ofstream os(path, std::ios::binary);
    if (!os) throw std::runtime_error("recording: cannot write '" + path + "': " + std::strerror(errno));
    write_recording_csv(os, channels_in(), channels_out(), {rows_.data(), frames_ * (n_in_ + n_out_)});
    os.flush();
    if (!os) throw std::runtime_error("recording: error while writing '" + path + "'");
  }

 private:
  Backend& backend_;
  std::size_t n_in_, n_out_, capacity_;
  std::vector<Counts> rows_;   // capacity_ rows of n_in_ + n_out_
  std::vector<Counts> held_;   // the D/A frame last written
  std::size_t frames_ = 0, dropped_ = 0;
  bool open_ = false;          // a row is being filled (the last read was stored)
};

enum class ReplayWrites : std::uint8_t { kCompare, kIgnore };

class ReplayDaq {
 public:
  // Throws std::runtime_error("replay file 'PATH', line N: ...") for a malformed file.
  explicit ReplayDaq(const std::string& path, ReplayWrites mode = ReplayWrites::kCompare) : mode_(mode) {
    std::ifstream is(path, std::ios::binary);
    if (!is) throw std::runtime_error("replay file '" + path + "': cannot open: " + std::strerror(errno));
    parse(is, path);
  }
  // The same from a stream; `name` is used in error messages.
  ReplayDaq(std::istream& is, const std::string& name, ReplayWrites mode = ReplayWrites::kCompare) : mode_(mode) {
    parse(is, name);
  }

  std::span<const ChannelDescriptor> channels_in() const noexcept { return in_; }
  std::span<const ChannelDescriptor> channels_out() const noexcept { return out_; }
  const char* error() const noexcept { return error_; }

  bool read(std::span<Counts> in) noexcept {
    if (in.size() != in_.size()) return fail("ReplayDaq::read: span size differs from channels_in()");
    if (next_ >= frames_) {  // past the end: the last codes held, all stale
      for (std::size_t i = 0; i < in.size(); ++i) in[i] = {frames_ ? row(frames_ - 1)[i].counts : 0, SampleStatus::kStale};
      for (Counts& c : current_out_) c.status = SampleStatus::kStale;
      next_ = frames_ + 1;
      return fail("ReplayDaq::read: past the end of the recording");
    }
    std::copy_n(row(next_), in.size(), in.begin());
    std::copy_n(row(next_) + in_.size(), out_.size(), current_out_.begin());
    ++next_;
    return true;
  }

  // Captures the frame (see last_write()); with ReplayWrites::kCompare, false if it differs
  // from the recording (counts or status), counted in mismatches().
  bool write(std::span<const Counts> out) noexcept {
    if (out.size() != out_.size()) return fail("ReplayDaq::write: span size differs from channels_out()");
    std::copy(out.begin(), out.end(), written_.begin());
    if (mode_ == ReplayWrites::kIgnore) return true;
    const std::size_t n = next_ == 0 ? 0 : next_ - 1;
    if (n >= frames_) return fail("ReplayDaq::write: past the end of the recording");
    const Counts* rec = row(n) + in_.size();
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (out[i].counts != rec[i].counts || out[i].status != rec[i].status) {
        if (mismatches_++ == 0) first_mismatch_ = n;
        return fail("ReplayDaq::write: the D/A frame differs from the recording");
      }
    }
    return true;
  }

  std::size_t frames() const noexcept { return frames_; }
  std::size_t position() const noexcept { return std::min(next_, frames_); }  // frames read so far
  std::size_t mismatches() const noexcept { return mismatches_; }
  std::size_t first_mismatch_frame() const noexcept { return first_mismatch_; }
  std::span<const Counts> last_write() const noexcept { return written_; }
  // The D/A frame recorded for the latest read (row position() − 1): what the recorded cycle
  // sent. Before the first read, code 0 kStale (a D/A not yet written, as recorded); past the
  // end, the last recorded frame with every sample kStale, as read() does for the A/D.
  std::span<const Counts> current_out() const noexcept { return current_out_; }
  std::span<const Counts> recorded_in(std::size_t n) const noexcept { return {row(n), in_.size()}; }
  std::span<const Counts> recorded_out(std::size_t n) const noexcept { return {row(n) + in_.size(), out_.size()}; }
  void rewind() noexcept {
    next_ = mismatches_ = first_mismatch_ = 0;
    error_ = "";
    std::fill(current_out_.begin(), current_out_.end(), Counts{0, SampleStatus::kStale});
  }

 private:
  ReplayWrites mode_;
  std::vector<std::unique_ptr<char[]>> units_;  // descriptors point here; stable when moved
  std::vector<ChannelDescriptor> in_, out_;
  std::vector<Counts> rows_, written_, current_out_;
  std::size_t frames_ = 0, next_ = 0, mismatches_ = 0, first_mismatch_ = 0;
  const char* error_ = "";

  const Counts* row(std::size_t n) const noexcept { return rows_.data() + n * (in_.size() + out_.size()); }
  bool fail(const char* why) noexcept {
    error_ = why;
    return false;
  }

  static std::vector<std::string_view> split(std::string_view line) {
    std::vector<std::string_view> cells;
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      cells.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) return cells;
      start = comma + 1;
    }
  }
  template <class T>
  static bool number(std::string_view s, T& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc{} && end == s.data() + s.size() && !s.empty();
  }
  static bool status(std::string_view s, SampleStatus& st) {
    for (auto c : {SampleStatus::kOk, SampleStatus::kStale, SampleStatus::kSaturated, SampleStatus::kError})
      if (s == to_string(c)) {
        st = c;
        return true;
      }
    return false;
  }

  void parse(std::istream& is, const std::string& name) {
    std::size_t line_no = 0;
    auto error = [&](const std::string& what) {
      return std::runtime_error("replay file '" + name + "', line " + std::to_string(line_no) + ": " + what);
    };
    std::string line;
    bool have_header = false;
    std::size_t width = 0;
    while (std::getline(is, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      const auto cells = split(line);
      if (!have_header) {
        parse_header(cells, error);
        have_header = true;
        width = in_.size() + out_.size();
        continue;
      }
      if (cells.size() != 1 + 2 * width)
        throw error("expected " + std::to_string(1 + 2 * width) + " columns, found " + std::to_string(cells.size()));
      std::size_t frame = 0;
      if (!number(cells[0], frame) || frame != frames_)
        throw error("frame number '" + std::string(cells[0]) + "', expected " + std::to_string(frames_));
      for (std::size_t i = 0; i < width; ++i) {
        const ChannelDescriptor& d = i < in_.size() ? in_[i] : out_[i - in_.size()];
        Counts c;
        if (!number(cells[1 + 2 * i], c.counts) || c.counts < 0 || c.counts > d.max_count())
          throw error("column " + std::to_string(2 + 2 * i) + ": count '" + std::string(cells[1 + 2 * i]) +
                      "' is not an integer in 0.." + std::to_string(d.max_count()));
        if (!status(cells[2 + 2 * i], c.status))
          throw error("column " + std::to_string(3 + 2 * i) + ": status '" + std::string(cells[2 + 2 * i]) +
                      "' is not one of ok, stale, saturated, error");
        rows_.push_back(c);
      }
      ++frames_;
    }
    if (!have_header) throw error("no header line (empty file?)");
    written_.assign(out_.size(), Counts{0, SampleStatus::kStale});
    current_out_ = written_;
  }

  template <class Error>
  void parse_header(const std::vector<std::string_view>& cells, Error& error) {
    if (cells.empty() || cells[0] != "frame") throw error("the header must start with 'frame'");
    if (cells.size() % 2 != 1) throw error("the header must have 'frame' then pairs of channel and status columns");
    for (std::size_t i = 1; i < cells.size(); i += 2) {
      const std::string_view c = cells[i];
      const bool is_in = c.starts_with("ai"), is_out = c.starts_with("ao");
      const std::size_t expected = is_in ? in_.size() : out_.size();
      const std::size_t open = c.find('['), close = c.size() ? c.size() - 1 : 0;
      std::size_t index = 0;
      if ((!is_in && !is_out) || (is_in && !out_.empty()) || open == std::string_view::npos || c[close] != ']' ||
          !number(c.substr(2, open - 2), index) || index != expected)
        throw error("column " + std::to_string(i + 1) + ": '" + std::string(c) + "' is not " + (is_out ? "ao" : "ai") +
                    std::to_string(expected) + "[unit;bits;min;max] (A/D channels first, numbered from 0)");
      const auto fields = [&] {
        std::vector<std::string_view> f;
        std::string_view body = c.substr(open + 1, close - open - 1);
        for (std::size_t s = 0;;) {
          const std::size_t semi = body.find(';', s);
          f.push_back(body.substr(s, semi == std::string_view::npos ? std::string_view::npos : semi - s));
          if (semi == std::string_view::npos) return f;
          s = semi + 1;
        }
      }();
      ChannelDescriptor d;
      if (fields.size() != 4 || !number(fields[1], d.bits) || d.bits < 1 || d.bits > 30 || !number(fields[2], d.min) ||
          !number(fields[3], d.max) || !(d.max > d.min))
        throw error("column " + std::to_string(i + 1) + ": '" + std::string(c) +
                    "' needs [unit;bits;min;max] with 1..30 bits and max > min");
      if (cells[i + 1] != std::string(c.substr(0, open)) + ".status")
        throw error("column " + std::to_string(i + 2) + ": expected '" + std::string(c.substr(0, open)) + ".status'");
      auto unit = std::make_unique<char[]>(fields[0].size() + 1);
      std::copy(fields[0].begin(), fields[0].end(), unit.get());
      unit[fields[0].size()] = '\0';
      d.unit = unit.get();
      units_.push_back(std::move(unit));
      (is_in ? in_ : out_).push_back(d);
    }
  }
};

}  // namespace runtime::io
